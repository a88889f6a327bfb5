simulate tests/app/bad_commands/trajectory_too_large.json --out {out}
