# Sourced by the shell benchmarks: json_field LOG KEY[.KEY...] prints a field of the last JSON line
# swarmtwin-loadgen wrote to LOG ("-" if absent; floats with one decimal).
json_field() { python3 -c 'import json,sys
d=json.loads([l for l in open(sys.argv[1]) if l.startswith("{")][-1])
for k in sys.argv[2].split("."): d=d.get(k) if isinstance(d,dict) else None
print("-" if d is None else (f"{d:.1f}" if isinstance(d,float) else d))' "$1" "$2"; }
