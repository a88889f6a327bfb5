simulate assets/scenarios/example1.json --threads 100000 --out {out}
