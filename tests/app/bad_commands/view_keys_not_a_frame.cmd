view assets/scenarios/example1.json --frames 5 --keys R@x --report {out}
