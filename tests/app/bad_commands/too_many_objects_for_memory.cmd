FINDPATH_MEMORY_LIMIT=1M render assets/scenarios/lattice1000.json --out {out}
