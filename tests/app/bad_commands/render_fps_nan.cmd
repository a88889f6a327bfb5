render assets/scenarios/example1.json --fps nan --out {out}
