FINDPATH_MEMORY_LIMIT=100M generate sphere-swap --count 1000000 --out {out}/swap.json
