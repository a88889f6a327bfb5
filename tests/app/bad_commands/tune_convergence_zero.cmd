tune assets/scenarios/example1.json --vary convergence:A1=0:5 --out {out}/t
