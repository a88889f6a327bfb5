FINDPATH_MEMORY_LIMIT=1M sweep assets/scenarios/example1.json --vary alpha=1..2000 --vary beta=1..2000 --out {out}
