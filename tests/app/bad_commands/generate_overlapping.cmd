generate ring-swap --count 100 --sphere-radius 3 --out {out}/ring.json
