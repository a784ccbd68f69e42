"""Share of training episodes that lifted, per 100k env steps, of each progress.csv given (and the logged wall-clock at the bin's end)."""
import csv, sys
def bins(path, width=100000):
    rows=list(csv.DictReader(open(path)))
    out={}
    for r in rows:
        b=int(float(r["timesteps"])-1)//width
        e=int(r["episodes"]); s=float(r["success_rate"])*e
        o=out.setdefault(b,[0,0,0.0, 0.0])
        o[0]+=e; o[1]+=s; o[3]=float(r["wall_seconds"])
    return out
paths=sys.argv[1:]
data=[bins(p) for p in paths]
print("steps        "+"  ".join(f"{p[-22:]:>22}" for p in paths))
for b in range(max(max(d) for d in data)+1):
    cells=[]
    for d in data:
        if b in d: e,s,_,w=d[b]; cells.append(f"{s/e:6.1%} of {e:4d} @{w:6.0f}s")
        else: cells.append(" "*22)
    print(f"{b*100}k-{(b+1)*100}k  "+"  ".join(cells))
