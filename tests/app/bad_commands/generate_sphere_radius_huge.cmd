generate sphere-swap --count 3 --sphere-radius 1e300 --out {out}/swap.json
