#!/usr/bin/env python3
# Edits one record of an ArduPilot DataFlash log for the bad-input suite: repeats the Nth
# record of a message type, or swaps it with the next one (usage: LOG NAME N repeat|swap OUT).
import sys
d=open(sys.argv[1],'rb').read(); name=sys.argv[2].encode(); nth=int(sys.argv[3]); mode=sys.argv[4]
i=0; typ=None; ln=None
while True:
    i=d.find(b'\xa3\x95\x80',i)
    if i<0: break
    if d[i+5:i+9].rstrip(b'\0')==name: typ=d[i+3]; ln=d[i+4]; break
    i+=3
assert typ is not None
hdr=b'\xa3\x95'+bytes([typ]); i=0; k=0
while True:
    i=d.find(hdr,i)
    if i<0: sys.exit(3)
    k+=1
    if k==nth: break
    i+=ln
j=d.find(hdr,i+ln)
if mode=='repeat': out=d[:i+ln]+d[i:i+ln]+d[i+ln:]
else: out=d[:i]+d[j:j+ln]+d[i+ln:j]+d[i:i+ln]+d[j+ln:]  # swap with the next one
open(sys.argv[5],'wb').write(out)
