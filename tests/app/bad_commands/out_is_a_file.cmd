simulate assets/scenarios/example1.json --out assets/scenarios/example1.json
