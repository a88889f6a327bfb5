view assets/scenarios/example1.json --frames 5 --screenshot {out}/shot.png
