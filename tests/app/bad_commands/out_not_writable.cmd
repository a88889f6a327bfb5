simulate assets/scenarios/example1.json --out /proc/findpath/out
