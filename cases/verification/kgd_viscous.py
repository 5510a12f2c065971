#!/usr/bin/python3
"""Viscous KGD against the zero-toughness formulas (docs/verification.md).

Usage: kgd_viscous.py RUN_DIR A0 WIDTH BAND [v|-] [SCENE]
  RUN_DIR  a `fracsim run` output folder (result.h5, summary.json)
  A0       notch half-length (m); WIDTH the block's width (m); the window is 2 A0 <= l <= WIDTH/8
  BAND     breaks within BAND (m) of the notch line count for the half-length
  v        print every step (- not)
  SCENE    the scene file, if not at summary.json's scene_file from the current folder
Net pressure = source-pore pressure - the scene's s_hmax (the stress across an x-notch).
Example: kgd_viscous.py out 0.6 24 0.3
"""
import json
import sys

import h5py
import numpy as np
import yaml

d=sys.argv[1]; a0=float(sys.argv[2]); W=float(sys.argv[3]); band=float(sys.argv[4]); verbose=len(sys.argv)>5 and sys.argv[5]=='v'
f=h5py.File(d+'/result.h5'); s=json.load(open(d+'/summary.json'))
Ep=s['elastic']['plane_strain_modulus_Pa']
sc=yaml.safe_load(open(sys.argv[6] if len(sys.argv)>6 else s['scene_file']))  # the scene, relative to the cwd of the run
mu=float(str(sc['fluid']['viscosity']).split()[0])*1e-3; mup=12*mu
Q0=float(str(sc['injection'][0]['rate']).split()[0])
S=float(str(sc.get('stress',{}).get('s_hmax','0 MPa')).split()[0])*1e6
w=f['wellbore/injection0']; t=w['time'][:]; p=w['pressure'][:]
et=f['events/time'][:]; ex=f['events/x'][:]; ey=f['events/y'][:]
c=W/2
px=f['particles/x'][:]; py=f['particles/y'][:]
# inlet pair: nearest particle above and below the centre line near x=c
near=np.abs(px-c)<0.15
ia=np.where(near&(py>c))[0]; ia=ia[np.argmin(py[ia])]
ib=np.where(near&(py<c))[0]; ib=ib[np.argmax(py[ib])]
far=px<3.0
snaps=[]
if 'snapshots' in f:
    for k in sorted(f['snapshots'].keys(), key=int):
        g=f['snapshots'][k]; tt=g.attrs.get('time', None)
        if tt is None and 'time' in g: tt=g['time'][()]
        uy=g['uy'][:]
        A=np.vstack([py[far],np.ones(far.sum())]).T; eps=np.linalg.lstsq(A,uy[far],rcond=None)[0][0]
        w0=(uy[ia]-uy[ib])-eps*(py[ia]-py[ib])
        snaps.append((float(tt),w0))
def lth(tk): return 0.616*(Ep*Q0**3*tk**4/mup)**(1/6)
def pth(tk): return 0.546*(mup*Ep**2/tk)**(1/3)
def wth(tk): return 1.13*(mup*Q0**3*tk**2/Ep)**(1/6)
ea=[];ep=[]
for k in range(len(t)):
    m=(et<=t[k]*(1+1e-12))&(np.abs(ey-c)<band)
    lo=min([c-a0]+list(ex[m])); hi=max([c+a0]+list(ex[m])); a=(hi-lo)/2
    L=lth(t[k]); P=pth(t[k]); inw=2*a0<=L<=W/8
    if inw: ea.append(a/L-1); ep.append((p[k]-S)/P-1)
    if verbose: print(f"t {t[k]:.4f} nb {m.sum():4d}/{(et<=t[k]*(1+1e-12)).sum():4d} a {a:.3f} l {L:.3f} ({100*(a/L-1):+6.1f}%) pnet {(p[k]-S)/1e6:7.2f} th {P/1e6:7.2f} ({100*((p[k]-S)/P-1):+6.1f}%){' *' if inw else ''}")
for tt,w0 in snaps:
    print(f"snapshot t {tt:.4f} w0 {w0*1e3:.3f} mm th {wth(tt)*1e3:.3f} mm ({100*(w0/wth(tt)-1):+.1f}%) l {lth(tt):.2f}")
# fluid front at end: farthest pore within band with p > S
fx=f['flow/x'][:]; fy=f['flow/y'][:]; fp=f['flow/pressure'][:]
m=(np.abs(fy-c)<band)&(fp>S)
front=(fx[m].max()-fx[m].min())/2 if m.any() else 0
mb=np.abs(ey-c)<band
print(f"end t {t[-1]:.4f}: fluid front half-length (p > S) {front:.3f} m, breaks extent {(ex[mb].max()-ex[mb].min())/2 if mb.any() else 0:.3f} m, l th {lth(t[-1]):.3f}; off-band breaks {(~mb).sum()} of {len(et)}")
ea=np.array(ea);ep=np.array(ep)
if len(ea): print(f"{d} band {band}: n {len(ea)} a mean {100*ea.mean():+.1f}% worst {100*abs(ea).max():.1f}%  p mean {100*ep.mean():+.1f}% worst {100*abs(ep).max():.1f}%  breaks {len(et)} K_m={4*np.sqrt(2/np.pi)*10.82e6*(Ep**3*mup*Q0)**-0.25:.2f} S/pscale {S/pth(t[-1]):.2f}")
