tune assets/scenarios/example1.json --vary alpha=5:5 --out {out}/t
