view tests/io/bad_scenarios/starts_in_obstacle.json --frames 1 --report {out}
