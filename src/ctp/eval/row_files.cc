#include "ctp/eval/row_files.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "ctp/common/error.h"
#include "ctp/common/text_file.h"

namespace ctp::eval {

namespace fs = std::filesystem;

void check_run_options(const std::string& out_dir, int jobs, std::size_t shard, std::size_t shards) {
  if (out_dir.empty()) throw InvalidInputError("--out: expected an output directory");
  if (jobs < 1 || jobs > 256) throw InvalidInputError("--jobs " + std::to_string(jobs) + ": expected 1 to 256");
  if (shards < 1 || shard >= shards) {
    throw InvalidInputError(fmt::format("--shard {}/{}: expected I/N with 0 <= I < N", shard, shards));
  }
}

bool check_description(const std::string& mine, const fs::path& file, const RunWords& w) {
  refuse_link(file);
  std::error_code ec;
  if (!fs::exists(file, ec) || (fs::is_regular_file(file, ec) && fs::file_size(file, ec) == 0)) return false;
  if (read_text_file(file, "the " + w.run + "'s description", kMaxJsonBytes) != mine) {
    throw InvalidInputError(fmt::format("{}: the episodes in this directory come from a different {} {}; use another --out", file.string(),
                                        w.run, w.differs));
  }
  return true;
}

ShardWork shard_work(std::size_t episodes, std::size_t shard, std::size_t shards, const std::set<std::size_t>& done) {
  ShardWork w;
  for (std::size_t i = shard; i < episodes; i += shards) {
    ++w.total;
    if (done.count(i)) {
      ++w.skipped;
    } else {
      w.todo.push_back(i);
    }
  }
  return w;
}

std::size_t run_rows(const std::vector<std::size_t>& todo, int jobs, AppendFile& out,
                     const std::function<std::string(std::size_t)>& row_csv, const ProgressFn& progress) {
  std::atomic<std::size_t> next{0};
  std::mutex mu;
  std::exception_ptr failure;
  std::size_t finished = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto work = [&] {
    for (;;) {
      {
        std::lock_guard guard(mu);
        if (failure) return;
      }
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size()) return;
      try {
        const std::string row = row_csv(todo[k]) + '\n';
        std::lock_guard guard(mu);
        out.append(row);  // one write: a kill leaves at most this row cut
        ++finished;
        if (progress) progress(finished, todo.size(), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      } catch (...) {
        std::lock_guard guard(mu);
        if (!failure) failure = std::current_exception();
        return;
      }
    }
  };
  std::vector<std::thread> threads;
  const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(jobs), std::max<std::size_t>(todo.size(), 1));
  for (std::size_t j = 0; j < n; ++j) threads.emplace_back(work);
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  return finished;
}

void create_rows_file(const fs::path& csv, const std::string& header) {
  if (!fs::exists(csv)) write_file_atomic(csv, header + "\n");  // never an empty file
}

void repair_cut_row(const fs::path& csv, std::uint64_t complete_bytes, const std::string& header) {
  if (complete_bytes == 0) {
    write_file_atomic(csv, header + "\n");  // not even the header was finished
  } else {
    truncate_file(csv, complete_bytes);
  }
}

namespace {

ShardDescription parse_shard_description(const std::string& text, const fs::path& file, const RunWords& w) {
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    ShardDescription s;
    s.episodes = j.at("episodes").get<std::size_t>();
    s.seed = j.at("seed").get<std::uint64_t>();
    for (const auto& p : j.at("planners")) s.planners.push_back(p.at("name").get<std::string>());
    if (s.planners.empty()) throw std::invalid_argument("no planners");
    return s;
  } catch (const std::exception&) {
    throw InvalidInputError(fmt::format("{}: expected a {} written by ctp {} (JSON with 'episodes', 'seed' and 'planners'); this shard's "
                                        "description is damaged: run the shard again into a fresh directory",
                                        file.string(), w.description_file(), w.run));
  }
}

}  // namespace

void ShardDescriptions::add(const fs::path& f, const RunWords& w, const std::function<void(const ShardDescription&)>& check) {
  // Each is parsed (and checked) on its own, so that a damaged one is the one named.
  std::string here = read_text_file(f, "the shard's " + w.run + " description", kMaxJsonBytes);
  ShardDescription parsed = parse_shard_description(here, f, w);
  if (check) check(parsed);
  if (file.empty()) {
    text = std::move(here);
    file = f.string();
    first = std::move(parsed);
  } else if (here != text) {
    throw InvalidInputError(fmt::format("{}: this shard comes from a different {} than {} {}", f.string(), w.run, file, w.merge_differs));
  }
}

std::string shard_row_mismatch(const ShardDescription& s, const RowPlace& r, const RunWords& w,
                               std::uint64_t (*seed_of)(std::uint64_t, std::size_t)) {
  const std::size_t np = s.planners.size();
  if (r.episode >= s.episodes) return fmt::format("the {} has episodes 0 to {}", w.run, s.episodes - 1);
  if (r.planner != s.planners[r.episode % np]) return fmt::format("its planner is '{}' in the {}", s.planners[r.episode % np], w.run);
  if (r.group != r.episode / np) return fmt::format("its {} is {} in the {}", w.group, r.episode / np, w.run);
  if (r.seed != seed_of(s.seed, r.group)) return fmt::format("its seed is {} in the {}", seed_of(s.seed, r.group), w.run);
  return {};
}

}  // namespace ctp::eval
