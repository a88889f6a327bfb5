FINDPATH_MEMORY_LIMIT=2M validate assets/scenarios/window.json --out {out}
