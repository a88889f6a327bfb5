simulate assets/scenarios/example1.json --ot {out}
