tune assets/scenarios/example1.json --vary alpha=1:5 --budget 0 --out {out}/t
