tune assets/scenarios/example1.json --vary alpha=-1:5 --out {out}/t
