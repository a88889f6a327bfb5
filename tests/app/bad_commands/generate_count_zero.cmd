generate sphere-swap --count 0 --out {out}/swap.json
