simulate assets/scenarios/example1.json --controller best --out {out}
