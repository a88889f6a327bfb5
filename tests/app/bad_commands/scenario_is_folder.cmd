simulate assets --out {out}
