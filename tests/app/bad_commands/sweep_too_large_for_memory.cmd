FINDPATH_MEMORY_LIMIT=3M sweep assets/scenarios/example1.json --vary beta=1,2,3,4 --jobs 4 --out {out}
