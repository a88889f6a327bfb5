FINDPATH_MEMORY_LIMIT=1M simulate assets/scenarios/lattice1000.json --out {out}
