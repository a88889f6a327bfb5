tune assets/scenarios/example1.json --vary alpha=1:0x10 --out {out}/t
