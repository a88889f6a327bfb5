view assets/scenarios/example1.json --frames 5 --clicks 100,200@3 --report {out}
