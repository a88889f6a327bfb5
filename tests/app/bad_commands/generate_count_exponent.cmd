generate random --count 1e3 --out {out}/random.json
