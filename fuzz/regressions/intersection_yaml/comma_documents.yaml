,ric intersection: arm whose stset rther.
name: *,