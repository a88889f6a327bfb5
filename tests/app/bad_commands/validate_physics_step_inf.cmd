validate assets/scenarios/example1.json --physics-step inf --out {out}
