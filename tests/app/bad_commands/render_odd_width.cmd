render assets/scenarios/example1.json --width 641 --out {out}
