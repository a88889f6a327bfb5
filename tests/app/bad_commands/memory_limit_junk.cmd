FINDPATH_MEMORY_LIMIT=abc simulate assets/scenarios/example1.json --out {out}
