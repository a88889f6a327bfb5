simulate assets/scenarios/example1.json --sample-every 0 --out {out}
