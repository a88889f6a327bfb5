simulate assets/scenarios/nowhere.json --out {out}
