generate ring-swap --count 12 --max-speed 1e-9 --out {out}/ring.json
