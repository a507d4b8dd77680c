#!/usr/bin/env python3
"""Checks the README's layer graph against the CMake files: every library and test links only to
the libraries the graph puts below it (directly or through others), and the graph is what the
targets link. Usage: check_layers.py [SOURCE_DIR]; exit status 1 with one line per violation."""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)


def readme_graph():
    text = (root / "README.md").read_text()
    block = text.split("### Layers", 1)[1].split("```", 2)[1]
    graph = {}
    for line in block.strip().splitlines():
        name, deps = (part.strip() for part in line.split("->"))
        name = "ctp" if name.startswith("ctp (") else name
        graph[name] = {d.strip() for d in deps.split(",") if d.strip()}
    return graph


def below(graph, name):
    seen, todo = set(), list(graph.get(name, ()))
    while todo:
        d = todo.pop()
        if d not in seen:
            seen.add(d)
            todo.extend(graph.get(d, ()))
    return seen


def cmake_links():
    """{target: (layer, {ctp layers linked})} for libraries, tests and testing helpers."""
    links = {}
    for f in sorted((root / "src" / "ctp").glob("*/CMakeLists.txt")):
        layer = f.parent.name
        text = f.read_text()
        for m in re.finditer(r"ctp_library\((\w+)(.*?)\)", text, re.S):
            body = m.group(2)
            deps = set(re.findall(r"\bctp_(\w+?)(?:_testing)?\b", " ".join(re.findall(r"(?<!TEST_)(?:DEPS|PRIVATE_DEPS)([^A-Z]*)", body))))
            tests = set(re.findall(r"\bctp_(\w+?)(?:_testing)?\b", " ".join(re.findall(r"TEST_DEPS([^A-Z]*)", body))))
            links[m.group(1)] = (layer, deps - {layer})
            links[m.group(1) + "_test"] = (layer, tests - {layer})
        for m in re.finditer(r"(?:ctp_test\((\w+)|target_link_libraries\((\w+_testing)\s+\w+)(.*?)\)", text, re.S):
            name = m.group(1) or m.group(2)
            links.setdefault(name, (layer, set()))
            links[name][1].update(set(re.findall(r"\bctp_(\w+?)(?:_testing)?\b", m.group(3))) - {layer})
    return links


def main():
    graph = readme_graph()
    bad = []
    layers = {p.parent.name for p in (root / "src" / "ctp").glob("*/CMakeLists.txt")} - {"common"}
    for layer in sorted(layers - set(graph)):
        bad.append(f"README: layer {layer} is not in the graph")
    for target, (layer, deps) in cmake_links().items():
        allowed = below(graph, layer) | {"common"}
        for d in sorted(deps - allowed):
            bad.append(f"src/ctp/{layer}/CMakeLists.txt: {target} links ctp_{d}, which the README does not put below {layer}")
    for layer, deps in graph.items():
        if layer == "ctp":
            continue
        direct = cmake_links().get(f"ctp_{layer}", (layer, set()))[1]
        for d in sorted(deps - direct):
            bad.append(f"README: {layer} -> {d}, but ctp_{layer} does not link ctp_{d}")
    for line in bad:
        print(line)
    print(f"layers: {len(bad)} problem(s)" if bad else "layers: the README's graph matches the CMake files")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
