sweep assets/scenarios/example1.json --vary max_acceleration=2,3 --out {out}/sweep
