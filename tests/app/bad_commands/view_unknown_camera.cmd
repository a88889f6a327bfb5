view assets/scenarios/example1.json --camera nope --frames 1 --report {out}
