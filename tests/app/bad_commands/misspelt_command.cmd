simualte assets/scenarios/example1.json --out {out}
