"""The replay page for real: a short walk writes replay.html; headless Chromium (Debian's, WebGL by
SwiftShader) opens it from the file at t = 0 and scrubbed to t = 4 s. The robot must be drawn in its
standing pose at t = 0 (its orange trunk on the screenshot, near the centre; the page's state the
standing height) and move when scrubbed (the base state follows the run's time series; the pictures
differ). The camera presets must frame it as named: follow (the default, 3/4), side (the trunk seen
edge-on), top (the trunk seen flat, x to the right), through their buttons (`#view=`) and their keys (2),
and keep it in view as it walks. Seen from the top, the ground has a 10 cm grid with 1 m lines and the
robot's shadow on the side away from the sun; seen from the side and in 3/4, every leg is one piece from the
trunk down to its foot (knees joined).
usage: replay_test.py BIN_DIR SCRATCH_DIR"""
import json
import os
import re
import subprocess
import sys

from PIL import Image

bin_dir, scratch = sys.argv[1], sys.argv[2]
run = os.path.join(scratch, "replay-walk")
os.makedirs(scratch, exist_ok=True)
subprocess.run([os.path.join(bin_dir, "solo12_walk"), "--scenario", "forward", "--out", run],
               check=True, capture_output=True, env=dict(os.environ))
page = os.path.join(run, "replay.html")
assert os.path.getsize(page) > 100_000, "replay.html too small"

CHROMIUM = ["chromium", "--headless=new", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
            "--window-size=800,600", "--hide-scrollbars", "--virtual-time-budget=3000", "--user-data-dir=" + os.path.join(scratch, "chromium")]
VIEW_HEIGHT = 552  # the 3-D view above the 48 px control bar


def render(name, fragment, html=page):
    """The page opened at `#fragment`: its screenshot, its state (the shown frame) and its DOM."""
    out = os.path.join(scratch, f"replay-{name}.png")
    dom = subprocess.run(CHROMIUM + ["--screenshot=" + out, "--dump-dom", f"file://{html}#{fragment}"], check=True,
                         capture_output=True, text=True, timeout=120).stdout
    m = re.search(r'<pre id="state">(.*?)</pre>', dom, re.S)
    assert m and m.group(1).strip(), f"{name}: the page did not render a frame (no state)"
    return Image.open(out).convert("RGB"), json.loads(m.group(1)), dom


def pixels(img, test, step=1):
    """The (x, y) of the 3-D view's pixels whose colour passes `test`."""
    px = img.load()
    return [(x, y) for y in range(0, VIEW_HEIGHT, step) for x in range(0, img.width, step) if test(*px[x, y])]


def is_trunk(r, g, b):  # the trunk's orange (0xff8c00), lit or in the shade
    return r > 140 and 0.4 * r < g < 0.7 * r and b < 60


def grey(r, g, b):
    return max(r, g, b) - min(r, g, b) < 12


def trunk(img):
    """The trunk's pixels: their count (every 2nd pixel sampled), centroid and bounding box."""
    ps = pixels(img, is_trunk, 2)
    assert ps, "no trunk on the screenshot"
    xs, ys = [p[0] for p in ps], [p[1] for p in ps]
    return len(ps), (sum(xs) / len(ps), sum(ys) / len(ps)), (min(xs), min(ys), max(xs), max(ys))


def centred(img, name):
    n, (cx, cy), _ = trunk(img)
    print(f"{name}: {n} trunk pixels (sampled every 2nd), centroid ({cx:.0f}, {cy:.0f})")
    assert n > 1000, f"{name}: the robot's trunk is not drawn"
    assert abs(cx - 400) < 200 and abs(cy - 276) < 180, f"{name}: the robot is not near the centre of the view"


def aspect(img):
    _, _, (x0, y0, x1, y1) = trunk(img)
    return (x1 - x0 + 2) / (y1 - y0 + 2)


def faces(img):
    """How many of the trunk's faces are in sight: each is flat-shaded in its own shade of orange (a run of
    10-level bins of red that each hold 4 % of the trunk's pixels or more)."""
    reds = [r for r, g, b in img.getdata() if is_trunk(r, g, b)]
    held = [sum(1 for r in reds if r // 10 == k) >= 0.04 * len(reds) for k in range(27)]
    return sum(1 for k in range(27) if held[k] and not (k and held[k - 1]))


def changed(a, b):
    return sum(1 for p, q in zip(a.getdata(), b.getdata()) if sum(abs(u - v) for u, v in zip(p, q)) > 60)


img0, s0, dom0 = render("t0", "t=0")
img4, s4, _ = render("t4", "t=4")
with open(os.path.join(run, "timeseries.csv")) as f:
    header = f.readline().strip().split(",")
    rows = [line.split(",") for line in f]
col = {name: i for i, name in enumerate(header)}
def truth_at(t, name):
    return min(((abs(float(r[col["t"]]) - t), float(r[col[name]])) for r in rows))[1]

# t = 0: standing, the base at the run's starting height and place
assert abs(s0["t"]) < 1e-9, s0
assert 0.2 < s0["base"][2] < 0.26, s0
assert abs(s0["base"][2] - truth_at(0.001, "z")) < 0.01, s0
centred(img0, "t = 0, follow")

# scrubbed to t = 4 s: the page's base is the run's, moved; the follow camera kept the robot in view
assert abs(s4["t"] - 4.0) < 0.021, s4
for k, name in ((0, "x"), (1, "y"), (2, "z")):
    assert abs(s4["base"][k] - truth_at(s4["t"], name)) < 0.01, (s4, name)
moved = ((s4["base"][0] - s0["base"][0]) ** 2 + (s4["base"][1] - s0["base"][1]) ** 2) ** 0.5
print(f"t = 4 s: the base moved {moved:.3f} m")
assert moved > 0.3
centred(img4, "t = 4 s, follow")
diff = changed(img0, img4)
print(f"pixels changed between t = 0 and t = 4 s: {diff}")
assert diff > 0.01 * img0.width * img0.height

# the camera presets: a button each (in the page's control bar), opened through them with `#view=`
for label in ("1 follow", "2 side", "3 top"):
    assert re.search(rf"<button[^>]*>{label}</button>", dom0), f"no camera button '{label}'"
side, _, _ = render("side", "t=0&view=side")
top, _, _ = render("top", "t=0&view=top")
centred(side, "t = 0, side")
centred(top, "t = 0, top")
views = {"follow": img0, "side": side, "top": top}
print("the trunk's on-screen width / height, its faces in sight: "
      + ", ".join(f"{k} {aspect(v):.1f}, {faces(v)}" for k, v in views.items()))
assert faces(img0) == 3, "follow: not the 3/4 view (the trunk's top, front and right faces)"
assert aspect(side) > 5 and faces(side) <= 2, "side: the trunk (0.448 × 0.053 m seen from the side) is not edge-on"
assert 1.6 < aspect(top) < 2.6 and faces(top) == 1, "top: the trunk (0.448 × 0.219 m from above) not seen flat, x across"
for a, b, name in ((img0, side, "follow/side"), (img0, top, "follow/top"), (side, top, "side/top")):
    assert changed(a, b) > 0.1 * img0.width * VIEW_HEIGHT, f"the {name} presets look alike"

# key 2 (a keypress on the page, after it loaded) at t = 4 s: the side view, still on the walking robot
keyed = os.path.join(run, "replay-key2.html")
with open(page) as f:
    html = f.read()
with open(keyed, "w") as f:
    f.write(html.replace("</body>", "<script>document.body.dispatchEvent(new KeyboardEvent('keydown', "
                                    "{key: '2', bubbles: true}))</script>\n</body>"))
side4, _, _ = render("key2-t4", "t=4", keyed)
centred(side4, "t = 4 s, side by key 2")
print(f"t = 4 s, key 2: trunk width / height {aspect(side4):.1f}")
assert aspect(side4) > 5, "key 2 did not give the side view"


# the grid, from the top: the ground below and beside the robot crossed by lines every 10 cm, every 10th
# darker (1 m); a cell about a fifth of the trunk's length on the screen (the trunk is 0.448 m long)
def runs(line, depth):
    """Where the runs darker than the line's usual shade by `depth` start."""
    lit = sorted(line)[len(line) // 2]
    return [i for i in range(1, len(line)) if line[i] < lit - depth <= line[i - 1]]


def spacing(starts):
    gaps = sorted(b - a for a, b in zip(starts, starts[1:]))
    return gaps[len(gaps) // 2] if gaps else 0


px = top.load()
row = [max(px[x, y][0] for y in range(495, 506)) for x in range(top.width)]  # a band: not along a line
column = [max(px[x, y][0] for x in range(95, 106)) for y in range(VIEW_HEIGHT)]
cell, metre, cell_up = spacing(runs(row, 15)), spacing(runs(row, 40)), spacing(runs(column, 15))
_, _, (x0, _, x1, _) = trunk(top)
print(f"top: grid lines every {cell} px across ({cell_up} px up), darker ones every {metre} px; the trunk {x1 - x0} px")
assert cell > 0 and abs(metre / cell - 10) < 1 and abs(cell_up - cell) <= 0.1 * cell, "top: no 10 cm and 1 m grid"
assert 0.15 < cell / (x1 - x0) < 0.3, "top: the grid's cells are not at the robot's scale"


# the shadow, from the top: ground pixels clearly darker than the lit ground (grey, in patches wider than a
# grid line) beside the trunk, away from the sun (which shines from +x, -y: the shadow is up-left on screen)
lit = sorted(r for r, g, b in top.getdata() if grey(r, g, b))
lit = lit[len(lit) // 2]  # most of the view is lit ground
def shaded(x, y):
    r, g, b = px[x, y]
    return grey(r, g, b) and 0.5 * lit < r < 0.85 * lit
shadow = [(x, y) for y in range(4, VIEW_HEIGHT - 3, 2) for x in range(4, top.width - 3, 2)
          if all(shaded(x + dx, y + dy) for dx, dy in ((0, 0), (3, 0), (-3, 0), (0, 3), (0, -3)))]
_, (cx, cy), _ = trunk(top)
sx, sy = (sum(p[0] for p in shadow) / max(1, len(shadow)), sum(p[1] for p in shadow) / max(1, len(shadow)))
print(f"top: lit ground {lit}, {len(shadow)} shadow pixels (sampled every 2nd), centroid ({sx:.0f}, {sy:.0f})")
assert len(shadow) > 1000, "top: no shadow on the ground"
assert sx < cx - 10 and sy < cy - 10, "top: the shadow is not on the side away from the sun"


# the legs, from the side and in the 3/4 view: the segments (blue) and the joints and feet (dark grey) form
# pieces that each touch the trunk (none stops at a knee or leaves a foot apart)
def leg(r, g, b):
    return (b > r + 30 and b >= g) or (max(r, g, b) < 90 and grey(r, g, b))


def legs_joined(img, name):
    px = img.load()
    mask = {(x, y) for y in range(VIEW_HEIGHT) for x in range(img.width) if leg(*px[x, y])}
    pieces = []
    while mask:
        todo, piece = [mask.pop()], []
        while todo:
            x, y = todo.pop()
            piece.append((x, y))
            for q in ((x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)):
                if q in mask:
                    mask.remove(q)
                    todo.append(q)
        if len(piece) >= 150:  # not a foothold marker
            pieces.append(piece)
    def touches_trunk(piece):
        return any(0 <= x + dx < img.width and 0 <= y + dy < VIEW_HEIGHT and is_trunk(*px[x + dx, y + dy])
                   for x, y in piece for dx in (-2, 0, 2) for dy in (-2, 0, 2))
    apart = [piece for piece in pieces if not touches_trunk(piece)]
    print(f"{name}: {len(pieces)} leg pieces, {len(apart)} apart from the trunk "
          + str([(min(x for x, _ in p), min(y for _, y in p), len(p)) for p in apart]))
    assert len(pieces) >= 2, f"{name}: no legs"
    assert not apart, f"{name}: a leg piece does not reach the trunk (knee or foot apart)"


legs_joined(side, "side")
legs_joined(img0, "follow")
print("replay page: drawn standing at t = 0, moved when scrubbed; camera presets, shadow and joined legs seen")
