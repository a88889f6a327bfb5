validate assets/scenarios/example1.json --physics-step 0.003 --out {out}
