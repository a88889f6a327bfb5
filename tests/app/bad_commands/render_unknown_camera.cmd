render assets/scenarios/example1.json --camera nowhere --out {out}
