simulate assets/scenarios/example1.json --out ""
