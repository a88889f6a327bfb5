generate ring-swap --count 3 --max-speed 0x10 --out {out}/ring.json
