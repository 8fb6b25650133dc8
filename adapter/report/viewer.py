"""The report's interactive 3D view: the assembly (parts, mirrors, screws, nuts, phone), both
cameras' ray bundles and the arms at the two ends of the slider's travel, drawn by three.js
(vendored, inlined) in one `<div>` of report.html that works offline.

Meshes travel as base64 little-endian float32 positions and uint32 indices in a JSON block;
the page draws them flat-shaded with their crease edges. Mouse: drag to turn, wheel to zoom,
right- or shift-drag to pan. For the browser test the page records on the viewer's element
`data-viewer` ("ready", "no-webgl" or "error: ..."), `data-lit-pixels` (pixels of the first
frame that are not background) and on <body> `data-errors` (uncaught errors, if any).
"""

from __future__ import annotations

import base64
import json
from dataclasses import dataclass
from importlib import resources

import numpy as np
import trimesh

from adapter.report.part_pictures import colour

RAY_LENGTH_MM = 160.0
"""How far the reflected ray bundles are drawn past the mirrors (the real ones go on to the
subject, metres away)."""


@dataclass(frozen=True)
class ViewerItem:
    """One thing in the view: a mesh, or line segments (E, 2, 3) when `lines` is set."""

    name: str
    group: str
    mesh: trimesh.Trimesh | None = None
    lines: np.ndarray | None = None
    opacity: float = 1.0
    colour: tuple[float, float, float] | None = None


def _b64(a: np.ndarray, dtype: str) -> str:
    return base64.b64encode(np.ascontiguousarray(a, dtype=dtype).tobytes()).decode()


def ray_bundle(view) -> tuple[trimesh.Trimesh, np.ndarray] | None:
    """(translucent surface, edge lines) of one camera's view: from the camera centre to the
    usable part of its mirror, and reflected from there (away from the virtual centre) for
    `RAY_LENGTH_MM`. None for an empty view."""
    poly = np.asarray(view.polygon_mm, float)
    if view.empty_reason is not None or len(poly) < 3:
        return None
    cam = view.camera.camera2phone[:3, 3]
    virt = view.centre_mm
    d = poly - virt
    far = poly + RAY_LENGTH_MM * d / np.linalg.norm(d, axis=1)[:, None]
    n = len(poly)
    verts = np.vstack([cam[None], poly, far])
    faces = []
    for i in range(n):
        j = (i + 1) % n
        faces.append((0, 1 + i, 1 + j))  # the cone in
        faces.append((1 + i, 1 + n + i, 1 + n + j))  # the bundle out
        faces.append((1 + i, 1 + n + j, 1 + j))
    lines = [(cam, p) for p in poly] + [(p, q) for p, q in zip(poly, far, strict=True)]
    return trimesh.Trimesh(verts, np.array(faces), process=False), np.array(lines)


def viewer_items(scene: dict[str, trimesh.Trimesh], slider_ends: dict, views) -> list[ViewerItem]:
    """The assembly scene (name -> mesh), the arms at each slider end (offset -> {arm name:
    mesh}) and the gate's views, as viewer items in groups."""
    items = []
    for name, mesh in sorted(scene.items()):
        group = (
            "mirrors"
            if name.startswith("mirror")
            else "screws"
            if name.startswith(("screw", "nut"))
            else "phone"
            if name == "phone_dummy"
            else name
        )
        items.append(ViewerItem(name, group, mesh, opacity=0.75 if group == "mirrors" else 1.0))
    for off, arms in sorted(slider_ends.items()):
        group = f"slider {off:+g} mm"
        for name, mesh in sorted(arms.items()):
            items.append(ViewerItem(f"{name} at {off:+g} mm", group, mesh, opacity=0.35))
    for v in views:
        bundle = ray_bundle(v)
        if bundle is None:
            continue
        surface, lines = bundle
        c = (0.95, 0.75, 0.1) if v.name == "front" else (0.2, 0.75, 0.35)
        items.append(ViewerItem(f"rays {v.name}", "rays", surface, opacity=0.18, colour=c))
        items.append(ViewerItem(f"ray edges {v.name}", "rays", lines=lines, colour=c))
    return items


def _payload(items: list[ViewerItem]) -> dict:
    out = []
    for it in items:
        c = it.colour or colour(it.name)
        entry = {"name": it.name, "group": it.group, "colour": list(c), "opacity": it.opacity}
        if it.lines is not None:
            entry["lines"] = _b64(np.asarray(it.lines).reshape(-1, 3), "<f4")
        else:
            entry["positions"] = _b64(it.mesh.vertices, "<f4")
            entry["indices"] = _b64(it.mesh.faces.ravel(), "<u4")
        out.append(entry)
    return {"items": out}


def three_source() -> str:
    """The vendored three.js module (see adapter/report/vendor/README.md)."""
    return resources.files("adapter.report").joinpath("vendor/three.module.min.js").read_text()


_STYLE = """<style>
.viewer{position:relative;width:100%;height:34rem;border:1px solid #ccc;background:#f7f8fa}
.viewer canvas{width:100%;height:100%;display:block;touch-action:none}
.viewer .toggles{position:absolute;top:.4rem;left:.5rem;background:#fffe;padding:.3rem .5rem;
border-radius:.3rem;font-size:.85rem;line-height:1.5}
.viewer .toggles label{display:block;cursor:pointer}
.viewer .fallback{display:none;max-width:100%}
</style>"""

_SCRIPT = r"""
(function(){
const root=document.getElementById('viewer');
const fail=function(m){root.setAttribute('data-viewer',m);
  const f=root.querySelector('.fallback'); if(f){f.style.display='block';}
  const c=root.querySelector('canvas'); if(c){c.style.display='none';}};
window.addEventListener('error',function(e){
  document.body.setAttribute('data-errors',(document.body.getAttribute('data-errors')||'')+
  String(e.message)+';');});
const probe=document.createElement('canvas');
if(!(probe.getContext('webgl2')||probe.getContext('webgl'))){fail('no-webgl');return;}
const src=document.getElementById('three-src').textContent;
const url=URL.createObjectURL(new Blob([src],{type:'text/javascript'}));
import(url).then(function(THREE){
  const data=JSON.parse(document.getElementById('viewer-data').textContent);
  const canvas=root.querySelector('canvas');
  const renderer=new THREE.WebGLRenderer({canvas:canvas,antialias:true,
    preserveDrawingBuffer:true});
  renderer.setPixelRatio(window.devicePixelRatio||1);
  const scene=new THREE.Scene(); scene.background=new THREE.Color(0xf7f8fa);
  scene.add(new THREE.HemisphereLight(0xffffff,0x667788,1.6));
  const key=new THREE.DirectionalLight(0xffffff,1.8);
  const camera=new THREE.PerspectiveCamera(35,1,1,20000);
  camera.add(key); key.position.set(-1,1,2); scene.add(camera);
  const groups={};
  const dec=function(b64,T){const s=atob(b64);const u=new Uint8Array(s.length);
    for(let i=0;i<s.length;i++){u[i]=s.charCodeAt(i);}return new T(u.buffer);};
  const box=new THREE.Box3();
  data.items.forEach(function(it){
    const col=new THREE.Color(it.colour[0],it.colour[1],it.colour[2]);
    let obj;
    if(it.lines){
      const g=new THREE.BufferGeometry();
      g.setAttribute('position',new THREE.BufferAttribute(dec(it.lines,Float32Array),3));
      obj=new THREE.LineSegments(g,new THREE.LineBasicMaterial({color:col}));
    }else{
      let g=new THREE.BufferGeometry();
      g.setAttribute('position',new THREE.BufferAttribute(dec(it.positions,Float32Array),3));
      g.setIndex(new THREE.BufferAttribute(dec(it.indices,Uint32Array),1));
      const edges=new THREE.EdgesGeometry(g,30);
      g=g.toNonIndexed(); g.computeVertexNormals();
      const translucent=it.opacity<1;
      const m=new THREE.MeshStandardMaterial({color:col,roughness:0.55,metalness:0.05,
        transparent:translucent,opacity:it.opacity,depthWrite:!translucent,
        side:translucent?THREE.DoubleSide:THREE.FrontSide,flatShading:true});
      obj=new THREE.Group(); obj.add(new THREE.Mesh(g,m));
      if(it.opacity>0.3){obj.add(new THREE.LineSegments(edges,
        new THREE.LineBasicMaterial({color:0x23232a,transparent:translucent,
        opacity:Math.min(1,it.opacity+0.2)})));}
      if(it.group.indexOf('slider')!==0&&it.group!=='rays'){box.expandByObject(obj);}
    }
    (groups[it.group]=groups[it.group]||[]).push(obj); scene.add(obj);
  });
  const toggles=root.querySelector('.toggles');
  Object.keys(groups).forEach(function(name){
    const l=document.createElement('label'); const c=document.createElement('input');
    c.type='checkbox'; c.checked=name.indexOf('slider')!==0; c.setAttribute('data-group',name);
    groups[name].forEach(function(o){o.visible=c.checked;});
    c.addEventListener('change',function(){groups[name].forEach(function(o){
      o.visible=c.checked;}); draw();});
    l.appendChild(c); l.appendChild(document.createTextNode(' '+name)); toggles.appendChild(l);
  });
  const target=box.getCenter(new THREE.Vector3());
  let radius=box.getSize(new THREE.Vector3()).length()*1.35;
  let theta=0.9, phi=1.1;  // about +y (the phone's long axis), from +y
  const up=new THREE.Vector3(0,1,0); camera.up.copy(up);
  function place(){
    camera.position.set(target.x+radius*Math.sin(phi)*Math.sin(theta),
      target.y+radius*Math.cos(phi), target.z+radius*Math.sin(phi)*Math.cos(theta));
    camera.lookAt(target);}
  function draw(){
    const w=canvas.clientWidth||800, h=canvas.clientHeight||500;
    renderer.setSize(w,h,false); camera.aspect=w/h; camera.updateProjectionMatrix();
    place(); renderer.render(scene,camera);}
  let drag=null;
  canvas.addEventListener('contextmenu',function(e){e.preventDefault();});
  canvas.addEventListener('pointerdown',function(e){drag={x:e.clientX,y:e.clientY,
    pan:e.button===2||e.shiftKey}; canvas.setPointerCapture(e.pointerId);});
  canvas.addEventListener('pointerup',function(){drag=null;});
  canvas.addEventListener('pointermove',function(e){
    if(!drag){return;} const dx=e.clientX-drag.x, dy=e.clientY-drag.y;
    drag.x=e.clientX; drag.y=e.clientY;
    if(drag.pan){const s=radius/canvas.clientHeight;
      const right=new THREE.Vector3().setFromMatrixColumn(camera.matrix,0);
      const upv=new THREE.Vector3().setFromMatrixColumn(camera.matrix,1);
      target.addScaledVector(right,-dx*s).addScaledVector(upv,dy*s);}
    else{theta-=dx*0.008; phi=Math.min(3.1,Math.max(0.05,phi-dy*0.008));}
    draw();});
  canvas.addEventListener('wheel',function(e){e.preventDefault();
    radius*=Math.exp(e.deltaY*0.001); draw();},{passive:false});
  window.addEventListener('resize',draw);
  draw();
  const gl=renderer.getContext(); const w=gl.drawingBufferWidth, h=gl.drawingBufferHeight;
  const px=new Uint8Array(w*h*4); gl.readPixels(0,0,w,h,gl.RGBA,gl.UNSIGNED_BYTE,px);
  let lit=0; for(let i=0;i<px.length;i+=4){
    if(Math.abs(px[i]-247)+Math.abs(px[i+1]-248)+Math.abs(px[i+2]-250)>24){lit++;}}
  root.setAttribute('data-lit-pixels',String(lit)); root.setAttribute('data-viewer','ready');
}).catch(function(e){fail('error: '+e);});
})();
"""


def viewer_html(items: list[ViewerItem], fallback_png: bytes) -> str:
    """The viewer's HTML: a canvas, the toggles, the data, three.js and the script; the
    fallback picture shows where WebGL is missing."""
    data = json.dumps(_payload(items), separators=(",", ":"))
    fallback = base64.b64encode(fallback_png).decode()
    return (
        f"{_STYLE}"
        '<div id="viewer" class="viewer" data-viewer="loading"><canvas></canvas>'
        '<div class="toggles"></div>'
        f'<img class="fallback" alt="the assembly" src="data:image/png;base64,{fallback}">'
        "</div>"
        f'<script type="application/json" id="viewer-data">{data}</script>'
        f'<script type="text/plain" id="three-src">{three_source()}</script>'
        f"<script>{_SCRIPT}</script>"
    )
