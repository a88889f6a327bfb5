generate ring-swap --count 3 --range 1e-250 --out {out}/ring.json
