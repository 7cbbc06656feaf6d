#!/usr/bin/env python3
"""The editor soak (scripts/soak.sh runs this; docs/soak.md has the figures).

Drives the real `kinema edit` on an X display with random but valid input
through xdotool, as tests/editor/editor_harness.h does: clicks and drags in the
viewport, the inspector and the timeline, typed numbers, keys, wheel, window
resizes, save, export, and opening the rigs one after another. The editor
rewrites its state dump every frame; that says where widgets are and what the
document is, and its frame counter paces the input (Dear ImGui 1.86 reads key
and button state once a frame, so a press is held for two frames).

The run is cut into segments: each opens a rig (the first is given on the
command line), takes its document, sends random input for a stretch, then
undoes until the history is empty and checks the document is back exactly.

It fails (exit 1, a line starting `soak: FAIL`) when the editor dies or stops
drawing frames, on any Vulkan validation message, when resident memory grows
10 % or more over its warm-up maximum, when undo does not give back the
opened document, or when a rig will not open or a save or export writes
nothing. The seed is printed first; SOAK_SEED=N replays the same choices
(timing under load still differs, so a replay is close, not identical).

usage: soak.py MINUTES RIG... (soak.sh resolves rig names and the display)
environment: KINEMA_BIN (the kinema binary), SOAK_OUT (scratch folder),
  SOAK_SEED, SOAK_SIZE (WxH, default 1024x700), SOAK_WARMUP (seconds)
"""

import collections
import json
import os
import random
import re
import shutil
import subprocess
import sys
import time

# Document fields outside the undo history (Document, not DocumentState):
# view and playback settings that the camera, toggles and transport change
# without an undo step. Everything else in the .kinema must come back exactly.
VIEW_FIELDS = ("camera", "display", "playback", "ik")

# Keys and how often each is pressed: the edits (keying, pasting, deleting) more
# than the rest, so that each stretch leaves a history worth undoing.
KEYS = {"i": 4, "shift+i": 3, "ctrl+v": 2, "Delete": 2, "x": 1, "ctrl+c": 2, "ctrl+z": 2, "ctrl+shift+z": 1,
        "ctrl+y": 1, "space": 2, "Left": 2, "Right": 2, "Up": 1, "Down": 1, "f": 1, "a": 1, "Escape": 1, "KP_4": 1,
        "KP_8": 1, "KP_Add": 1, "KP_Subtract": 1}
# Widgets that are never clicked at random: the prompts are driven on purpose.
UNCLICKED = ("menu.", "open.path", "save.path", "export.path", "quit.")
FRAME_TIMEOUT_S = 120  # no new frame for this long: the editor is not answering
RSS_GROWTH_LIMIT = 0.10


class Failure(Exception):
    pass


def log(text):
    print(f"soak: {text}", flush=True)


class Editor:
    """The editor process, its window, its dump and its memory."""

    def __init__(self, binary, rig, out, size):
        self.out = out
        self.dump = os.path.join(out, "state.json")
        self.log_path = os.path.join(out, "editor.log")
        self.window = ""
        self.width, self.height = map(int, size.split("x"))  # kept by resize()
        self.launch([binary, "edit", rig, "--size", size, "--dump-state", self.dump, "--dump-every", "1"])

    def launch(self, command, retry=True):
        if os.path.exists(self.dump):
            os.remove(self.dump)
        # Recovery files of its own, never in the user's state folder.
        env = dict(os.environ, XDG_STATE_HOME=os.path.join(self.out, "xdg-state"))
        with open(self.log_path, "w") as err:
            self.proc = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=err, env=env)
        deadline = time.time() + FRAME_TIMEOUT_S
        while time.time() < deadline:
            # A loaded X server now and then refuses a connection (as editor_harness.h knows): once more.
            if retry and self.proc.poll() is not None and "Failed to open display" in self.log_tail():
                log("the X server refused the editor once; retrying")
                return self.launch(command, retry=False)
            self.check_alive()
            if not self.window:
                found = subprocess.run(["xdotool", "search", "--pid", str(self.proc.pid), "--name", "Kinema"],
                                       capture_output=True, text=True).stdout.split()
                self.window = found[0] if found else ""
            if self.window and self.frames() >= 3:
                return
            time.sleep(0.1)
        raise Failure(f"the editor did not show its window within {FRAME_TIMEOUT_S} s\n{self.log_tail()}")

    def log_tail(self):
        with open(self.log_path, errors="replace") as f:
            return "".join(f.readlines()[-30:])

    def check_alive(self):
        code = self.proc.poll()
        if code is not None:
            what = f"signal {-code}" if code < 0 else f"status {code}"
            raise Failure(f"the editor exited ({what}); its log ends:\n{self.log_tail()}")

    def text(self):
        try:
            with open(self.dump) as f:
                return f.read()
        except FileNotFoundError:
            return ""

    def frames(self):
        m = re.search(r'"frames": (\d+)', self.text())
        return int(m.group(1)) if m else 0

    def state(self):
        for _ in range(50):  # the dump is replaced atomically; a missing one is retried
            try:
                return json.loads(self.text())
            except ValueError:
                time.sleep(0.02)
        raise Failure("the state dump cannot be read")

    def wait_frames(self, n):
        target = self.frames() + n
        deadline = time.time() + FRAME_TIMEOUT_S
        while self.frames() < target:
            self.check_alive()
            if time.time() > deadline:
                raise Failure(f"the editor drew no frame for {FRAME_TIMEOUT_S} s (hung); its log ends:\n"
                              f"{self.log_tail()}")
            time.sleep(0.03)

    def rss_kib(self):
        with open(f"/proc/{self.proc.pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
        return 0

    def xdotool(self, *args):
        result = subprocess.run(["xdotool", *map(str, args)], capture_output=True, text=True)
        if result.returncode != 0:
            self.check_alive()
            raise Failure(f"xdotool {' '.join(map(str, args))} failed: {result.stderr.strip()}")

    # Input, in window pixels, held across frames as a hand would.
    def move(self, x, y):
        # Inside the window: a drag that overshoots a widget stops at the edge.
        x = min(max(int(round(x)), 0), self.width - 1)
        y = min(max(int(round(y)), 0), self.height - 1)
        self.xdotool("mousemove", "--window", self.window, x, y)
        self.wait_frames(1)

    def press(self, button, modifiers=""):
        if modifiers:
            self.xdotool("keydown", modifiers)
        self.xdotool("mousedown", button)
        self.wait_frames(2)
        self.xdotool("mouseup", button)
        if modifiers:
            self.xdotool("keyup", modifiers)
        self.wait_frames(2)

    def click(self, x, y, modifiers="", button=1):
        self.move(x, y)
        self.press(button, modifiers)

    def drag(self, x0, y0, x1, y1, button=1, modifiers="", steps=6):
        self.move(x0, y0)
        if modifiers:
            self.xdotool("keydown", modifiers)
        self.xdotool("mousedown", button)
        self.wait_frames(2)
        for i in range(1, steps + 1):
            self.move(x0 + (x1 - x0) * i / steps, y0 + (y1 - y0) * i / steps)
        self.wait_frames(1)
        self.xdotool("mouseup", button)
        if modifiers:
            self.xdotool("keyup", modifiers)
        self.wait_frames(2)

    def key(self, keys):
        self.xdotool("keydown", keys)
        self.wait_frames(2)
        # The key before its modifiers: two frames can outlast the X server's
        # autorepeat delay under load, and a repeat of a key whose Ctrl is
        # already up types it (Ctrl+A in a path prompt typed an "a").
        *modifiers, main = keys.split("+")
        self.xdotool("keyup", main)
        if modifiers:
            self.xdotool("keyup", "+".join(reversed(modifiers)))
        self.wait_frames(2)

    def type(self, text):
        self.xdotool("type", "--delay", 20, "--", text)
        self.wait_frames(2)

    def quit(self):
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()


def document_of(state, opened_file):
    """The dump's document without view settings, its rig path made absolute
    (it is written relative to the document, which a save moves)."""
    doc = {k: v for k, v in state["document"].items() if k not in VIEW_FIELDS}
    base = os.path.dirname(state["path"] or opened_file)
    doc["rig"] = os.path.normpath(os.path.join(base, doc["rig"]))
    return doc


def first_difference(a, b, where="document"):
    if type(a) is not type(b):
        return f"{where}: {json.dumps(a)[:200]} != {json.dumps(b)[:200]}"
    if isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                return f"{where}.{k}: only in {'the first' if k in a else 'the undone'}"
            d = first_difference(a[k], b[k], f"{where}.{k}")
            if d:
                return d
        return None
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{where}: {len(a)} items != {len(b)}"
        for i, (x, y) in enumerate(zip(a, b)):
            d = first_difference(x, y, f"{where}[{i}]")
            if d:
                return d
        return None
    return None if a == b else f"{where}: {a!r} != {b!r}"


class Soak:
    def __init__(self, minutes, rigs, binary, out, seed, size, warmup):
        self.rigs, self.binary, self.out, self.size = rigs, binary, out, size
        self.rng = random.Random(seed)
        self.total_s = minutes * 60.0
        self.warmup_s = warmup
        self.events = collections.Counter()
        self.messages = collections.Counter()
        self.rss = []  # (seconds since start, KiB, rig, warming up)
        self.segment = 0
        self.undo_checks = 0
        self.undone_steps = 0
        self.segments = collections.Counter()
        self.saves = 0
        self.editor = None

    # --- the run -------------------------------------------------------------

    def run(self):
        self.start = time.time()
        with open(os.path.join(self.out, "rss.tsv"), "w") as f:
            f.write("seconds\tVmRSS_KiB\trig\n")
        self.editor = Editor(self.binary, self.rigs[0], self.out, self.size)
        log(f"editor pid {self.editor.proc.pid}, window {self.editor.window}")
        try:
            while self.segment == 0 or self.elapsed() < self.total_s - 10:  # no segment too short to edit in
                rig = self.rigs[self.segment % len(self.rigs)]
                if self.segment > 0:
                    self.open(rig)
                self.soak_rig(rig)
                self.segment += 1
            self.check_validation(self.editor.state())
            self.check_rss(final=True)
        finally:
            self.editor.quit()
        self.check_log()

    def elapsed(self):
        return time.time() - self.start

    def soak_rig(self, rig):
        """One segment: the document as opened, random input, then undo it all."""
        self.segments[rig] += 1
        self.editor.wait_frames(2)
        first = self.editor.state()
        if first["undo_depth"] != 0:
            raise Failure(f"{rig} opened with {first['undo_depth']} undo steps")
        opened = document_of(first, rig)
        # Stretches of about 2 minutes, shorter in short runs so that every rig gets its turn.
        stretch = min(120.0, max(15.0, self.total_s / (2 * len(self.rigs))))
        end = min(self.elapsed() + stretch, self.total_s - 5)
        while self.elapsed() < end:
            self.random_event(rig)
        self.undo_all_and_compare(rig, opened)

    def undo_all_and_compare(self, rig, opened):
        e = self.editor
        self.settle()
        s = e.state()
        presses = 0
        limit = 2 * s["undo_depth"] + 20
        while s["undo_depth"] > 0:
            if presses >= limit:
                raise Failure(f"{rig}: {limit} presses of Ctrl+Z left {s['undo_depth']} undo steps")
            e.key("ctrl+z")
            self.events["undo-all ctrl+z"] += 1
            presses += 1
            s = e.state()
            self.dismiss_messages(s)
            s = e.state()
        difference = first_difference(opened, document_of(s, rig))
        if difference:
            with open(os.path.join(self.out, "undo-first.json"), "w") as f:
                json.dump(opened, f, indent=1)
            with open(os.path.join(self.out, "undo-last.json"), "w") as f:
                json.dump(document_of(s, rig), f, indent=1)
            raise Failure(f"{rig}: after {presses} undos the document differs from the one opened: {difference} "
                          f"(both in {self.out}/undo-first.json, undo-last.json)")
        self.undo_checks += 1
        self.undone_steps += presses
        log(f"{self.elapsed():7.1f} s  {os.path.basename(rig)}: undo of {presses} steps gave back the opened "
            f"document; {sum(self.events.values())} events so far, RSS {e.rss_kib()} KiB")

    def settle(self):
        """No button held, no message, no popup, no field being typed in: the
        state in which shortcuts reach the editor."""
        e = self.editor
        for button in (1, 2, 3):
            e.xdotool("mouseup", button)
        e.key("Escape")
        self.dismiss_messages(e.state())
        s = e.state()
        e.click(s["window"]["width"] / 2, s["window"]["height"] - 8)  # the status bar: nothing to click there
        self.dismiss_messages(e.state())

    # --- checks --------------------------------------------------------------

    def after_event(self):
        s = self.editor.state()
        self.check_validation(s)
        self.dismiss_messages(s)
        now = self.elapsed()
        if not self.rss or now - self.rss[-1][0] >= 2.0:
            self.rss.append((now, self.editor.rss_kib(), self.current_rig, self.warming_up(now)))
            with open(os.path.join(self.out, "rss.tsv"), "a") as f:  # to plot, or watch a long run
                f.write(f"{now:.1f}\t{self.rss[-1][1]}\t{os.path.basename(self.current_rig)}\n")
            self.check_rss(final=False)

    def check_validation(self, s):
        if s["validation_messages"]:
            raise Failure(f"{s['validation_messages']} Vulkan validation messages; the editor's log ends:\n"
                          f"{self.editor.log_tail()}")

    def check_log(self):
        with open(self.editor.log_path, errors="replace") as f:
            found = [line for line in f if line.startswith("kinema: vulkan")]
        if found:
            raise Failure(f"the editor's log has {len(found)} validation messages, the first: {found[0].strip()}")

    def warming_up(self, t):
        """The warm-up: the first `warmup` seconds and, when rigs take turns, the
        first round of them (each rig settles allocations of its own)."""
        return t <= self.warmup_s or (len(self.rigs) > 1 and self.segment < len(self.rigs))

    def baseline(self):
        """The warm-up's largest RSS, once it is over (else None)."""
        if not self.rss or self.rss[-1][3]:
            return None
        return max(kib for _, kib, _, warming in self.rss if warming)

    def check_rss(self, final):
        base = self.baseline()
        if base is None:
            if final:
                log("warning: the run ended inside its warm-up; memory was not checked")
            return
        t, kib, _, _ = self.rss[-1]
        if kib >= base * (1 + RSS_GROWTH_LIMIT):
            raise Failure(f"resident memory grew from {base} KiB (warm-up maximum) to {kib} KiB at {t:.0f} s: "
                          f"{100.0 * (kib - base) / base:.1f} % (limit {100 * RSS_GROWTH_LIMIT:.0f} %)")

    def dismiss_messages(self, s):
        for _ in range(2 * len(s["messages"]) + 5):
            if not s["messages"]:
                return
            text, count = s["messages"][0], len(s["messages"])
            self.editor.key("Escape")
            s = self.editor.state()
            if len(s["messages"]) < count:
                self.messages[text[:90]] += 1
        if not s["messages"]:
            return
        raise Failure(f"a message will not go away: {s['messages'][0]}")

    # --- input ---------------------------------------------------------------

    def random_event(self, rig):
        self.current_rig = rig
        kinds = [(self.click_viewport, 10), (self.drag_viewport, 10), (self.click_panel, 10),
                 (self.click_widget, 12), (self.click_key, 6), (self.drag_timeline, 8), (self.drag_slider, 8),
                 (self.type_number, 8), (self.press_key, 24), (self.wheel, 3), (self.resize, 1.5),
                 (self.save, 1), (self.export, 1)]
        action = self.rng.choices([k for k, _ in kinds], weights=[w for _, w in kinds])[0]
        action(self.editor.state())
        self.after_event()

    def layout(self, s):
        w, h = s["window"]["width"], s["window"]["height"]
        x0, y0, x1, y1 = s["view_rect"]
        return w, h, (x0, y0, x1, y1)

    def point_in(self, rect, margin=4):
        x0, y0, x1, y1 = rect
        return (self.rng.uniform(x0 + margin, max(x0 + margin, x1 - margin)),
                self.rng.uniform(y0 + margin, max(y0 + margin, y1 - margin)))

    def visible(self, s, px):
        x0, y0, x1, y1 = s["view_rect"]
        return x0 + 2 < px[0] < x1 - 2 and y0 + 2 < px[1] < y1 - 2

    def click_viewport(self, s):
        tips = [p for p in s["ui"]["tip_pixels"] if self.visible(s, p)]
        if tips and self.rng.random() < 0.6:
            x, y = self.rng.choice(tips)
            self.events["click viewport bone"] += 1
        else:
            x, y = self.point_in(s["view_rect"])
            self.events["click viewport"] += 1
        self.editor.click(x, y)

    def drag_viewport(self, s):
        grabs = []
        for t in s["targets"]:
            grabs.append(t["pixel"])
            grabs += t.get("ring_pixels", [])
            if t.get("pole_pixel"):
                grabs.append(t["pole_pixel"])
        grabs = [p for p in grabs if self.visible(s, p)]
        x1, y1 = self.point_in(s["view_rect"])
        ways = [("drag viewport target", 1, ""), ("drag viewport orbit", 3, ""), ("drag viewport pan", 2, ""),
                ("drag viewport pan", 3, "shift"), ("drag viewport orbit", 1, "alt"), ("drag viewport", 1, "")]
        if grabs and self.rng.random() < 0.5:
            name, button, modifiers = ways[0]
            x0, y0 = self.rng.choice(grabs)
        else:
            name, button, modifiers = self.rng.choice(ways[1:])
            x0, y0 = self.point_in(s["view_rect"])
        self.events[name] += 1
        self.editor.drag(x0, y0, x1, y1, button, modifiers, steps=self.rng.randint(3, 8))

    def click_panel(self, s):
        w, h, (vx0, vy0, vx1, vy1) = self.layout(s)
        if self.rng.random() < 0.5:
            rect, name = (0, vy0, vx0, h - 26), "click inspector"
        else:
            rect, name = (0, vy1, w, h - 26), "click timeline"
        self.events[name] += 1
        self.editor.click(*self.point_in(rect, 2), modifiers=self.rng.choice(["", "", "", "shift", "ctrl"]))

    def click_widget(self, s):
        names = [n for n in s["ui"]["rects"] if not n.startswith(UNCLICKED)]
        if not names:
            return self.click_panel(s)
        name = self.rng.choice(names)
        self.events["click widget"] += 1
        self.editor.click(*self.point_in(s["ui"]["rects"][name], 2))

    def key_times(self, s):
        """(bone, time) of the current clip's keys, from the dump's document."""
        doc = s["document"]
        clip = doc["clips"][doc["clip"]]
        keys = []
        for track in clip.get("tracks", []):
            for key in track.get("keys", []):
                keys.append((track["bone"], key["t"]))
        return keys

    def ruler_x(self, s, t):
        ui = s["ui"]
        return ui["ruler_x0"] + t / ui["timeline_length"] * (ui["ruler_x1"] - ui["ruler_x0"])

    def click_key(self, s):
        keys = [(b, t) for b, t in self.key_times(s) if str(b) in s["ui"]["rows"]]
        if not keys:
            return self.click_panel(s)
        bone, t = self.rng.choice(keys)
        self.events["click key"] += 1
        self.editor.click(self.ruler_x(s, t), s["ui"]["rows"][str(bone)],
                          modifiers=self.rng.choice(["", "", "shift", "ctrl"]))

    def drag_timeline(self, s):
        ui = s["ui"]
        ruler = ui["rects"].get("timeline.ruler")
        keys = [(b, t) for b, t in self.key_times(s) if str(b) in ui["rows"]]
        x1 = self.rng.uniform(ui["ruler_x0"], ui["ruler_x1"])
        choice = self.rng.random()
        if keys and choice < 0.4:
            bone, t = self.rng.choice(keys)
            self.events["drag key"] += 1
            y = ui["rows"][str(bone)]
            self.editor.drag(self.ruler_x(s, t), y, x1, y, steps=self.rng.randint(2, 6))
        elif ruler and choice < 0.8:
            self.events["drag ruler (scrub)"] += 1
            y = 0.5 * (ruler[1] + ruler[3])
            self.editor.drag(self.rng.uniform(ui["ruler_x0"], ui["ruler_x1"]), y, x1, y, steps=self.rng.randint(2, 6))
        elif "timeline.curves" in ui["rects"]:
            self.events["drag curves"] += 1
            rect = ui["rects"]["timeline.curves"]
            self.editor.drag(*self.point_in(rect), *self.point_in(rect), steps=self.rng.randint(2, 6))
        else:
            return self.click_panel(s)

    def drag_slider(self, s):
        sliders = [n for n in s["ui"]["rects"] if n.startswith(("pose.slider.", "pose.drag.", "ik.weights."))]
        if not sliders:
            return self.click_viewport(s)
        x0, y0, x1, y1 = s["ui"]["rects"][self.rng.choice(sliders)]
        y = 0.5 * (y0 + y1)
        self.events["drag slider"] += 1
        self.editor.drag(self.rng.uniform(x0 + 2, x1 - 2), y, self.rng.uniform(x0 - 20, x1 + 20), y,
                         steps=self.rng.randint(2, 6))

    def type_number(self, s):
        fields = [n for n in s["ui"]["rects"]
                  if n.startswith(("limits.min.", "limits.max.", "pose.drag.", "ik.chain.", "ik.weights."))
                  or n == "timeline.length"]
        if not fields:
            return self.press_key(s)
        name = self.rng.choice(fields)
        if name.startswith("limits."):
            value = f"{self.rng.uniform(-180, 180):.1f}"
        elif name.startswith("pose."):
            value = f"{self.rng.uniform(-120, 120):.2f}"
        elif name == "timeline.length":
            value = f"{self.rng.uniform(0.2, 6):.2f}"
        elif name.startswith("ik.chain."):
            value = str(self.rng.randint(0, 4))
        else:
            value = f"{self.rng.uniform(0, 1):.2f}"
        # A drag field takes text after Ctrl+click; the others on a click.
        self.editor.click(*self.point_in(s["ui"]["rects"][name], 2),
                          modifiers="ctrl" if name.startswith(("pose.drag.", "ik.weights.")) else "")
        self.editor.key("ctrl+a")
        self.editor.type(value)
        self.editor.key("Return")
        self.events["type number"] += 1

    def press_key(self, s):
        keys = self.rng.choices(list(KEYS), weights=list(KEYS.values()))[0]
        x, y = self.point_in(s["view_rect"])
        self.editor.move(x, y)  # shortcuts act wherever the mouse is; the viewport is the usual place
        self.editor.key(keys)
        self.events[f"key {keys}"] += 1

    def wheel(self, s):
        x, y = self.point_in(s["view_rect"])
        self.editor.move(x, y)
        button = self.rng.choice([4, 5])
        for _ in range(self.rng.randint(1, 4)):
            self.editor.xdotool("click", button)
        self.editor.wait_frames(2)
        self.events["wheel"] += 1

    def resize(self, s):
        w, h = self.rng.randint(820, 1180), self.rng.randint(620, 800)
        self.editor.xdotool("windowsize", self.editor.window, w, h)
        self.editor.width, self.editor.height = w, h
        self.editor.wait_frames(4)
        self.events["resize"] += 1

    def prompt(self, s, keys, field, path):
        """A file prompt: the shortcut, the path typed over the suggestion, Return."""
        self.editor.key(keys)
        for _ in range(10):
            if field in self.editor.state()["ui"]["rects"]:
                break
            self.editor.wait_frames(1)
        else:
            return False
        self.editor.key("ctrl+a")
        self.editor.type(path)
        self.editor.key("Return")
        self.editor.wait_frames(3)
        return True

    def written_since(self, path, when):
        for _ in range(30):
            if os.path.exists(path) and os.path.getmtime(path) >= when:
                return True
            self.editor.wait_frames(1)
        return False

    def save(self, s):
        self.settle()
        s = self.editor.state()
        before = time.time() - 1
        path = s["path"]
        if path:
            self.editor.key("ctrl+s")  # the document has a path: saved in place
        else:
            path = os.path.join(self.out, f"soak-{self.saves % 3}.kinema")
            if not self.prompt(s, "ctrl+s", "save.path", path):
                raise Failure("Ctrl+S showed no save prompt")
        if not self.written_since(path, before):
            raise Failure(f"saving {path} wrote nothing; messages: {self.editor.state()['messages']}")
        self.saves += 1
        self.events["save"] += 1

    def export(self, s):
        self.settle()
        before = time.time() - 1
        path = os.path.join(self.out, "soak-export" + self.rng.choice([".glb", ".gltf"]))
        if not self.prompt(s, "ctrl+e", "export.path", path):
            raise Failure("Ctrl+E showed no export prompt")
        if not self.written_since(path, before):
            raise Failure(f"exporting {path} wrote nothing; messages: {self.editor.state()['messages']}")
        self.events["export"] += 1

    def open(self, rig):
        e = self.editor
        self.current_rig = rig
        self.settle()
        if not self.prompt(e.state(), "ctrl+o", "open.path", rig):
            raise Failure("Ctrl+O showed no open prompt")
        for _ in range(20):
            s = e.state()
            if s["messages"]:
                raise Failure(f"opening {rig} failed: {s['messages'][0]}")
            if (s["path"] == "" and s["undo_depth"] == 0 and "open.path" not in s["ui"]["rects"]
                    and s["document"]["rig"] == os.path.basename(rig)):
                self.events["open rig"] += 1
                return
            e.wait_frames(1)
        raise Failure(f"{rig} did not open")

    # --- the summary ---------------------------------------------------------

    def summary(self):
        print("soak: summary")
        minutes = self.elapsed() / 60
        print(f"  minutes {minutes:.1f}, events {sum(self.events.values())}, segments "
              + ", ".join(f"{os.path.basename(r)} {n}" for r, n in self.segments.items()))
        for name, n in sorted(self.events.items()):
            print(f"    {n:6d}  {name}")
        if self.rss:
            kib = [k for _, k, _, _ in self.rss]
            base = self.baseline()
            after = [k for _, k, _, warming in self.rss if not warming]
            growth = f"{100.0 * (max(after) - base) / base:+.1f} %" if base and after else "n/a"
            print(f"  RSS KiB: first {kib[0]}, warm-up max {base if base is not None else 'n/a'}, "
                  f"max after warm-up {max(after) if after else 'n/a'} ({growth}), last {kib[-1]} "
                  f"({len(kib)} samples in {self.out}/rss.tsv; warm-up {self.warmup_s:.0f} s"
                  + (", and the first round of rigs)" if len(self.rigs) > 1 else ")"))
        state = self.editor.state() if self.editor and os.path.exists(self.editor.dump) else {}
        print(f"  validation messages {state.get('validation_messages', 'n/a')}, undo checks passed "
              f"{self.undo_checks} ({self.undone_steps} steps undone in all), saves {self.saves}")
        if self.messages:
            print("  editor messages (dismissed):")
            for text, n in self.messages.most_common():
                print(f"    {n:6d}  {text}")


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    minutes = float(sys.argv[1])
    rigs = [os.path.abspath(r) for r in sys.argv[2:]]
    out = os.environ.get("SOAK_OUT") or "/tmp/kinema-soak"
    os.makedirs(out, exist_ok=True)
    # A run that failed leaves the editor's recovery files behind; the next
    # run's editor would offer them once it saves under the same name, and a
    # random click taking the offer replaces the document without an undo step.
    shutil.rmtree(os.path.join(out, "xdg-state"), ignore_errors=True)
    seed = int(os.environ.get("SOAK_SEED") or random.SystemRandom().randrange(1 << 31))
    warmup = float(os.environ.get("SOAK_WARMUP") or min(60.0, minutes * 60 / 3))
    size = os.environ.get("SOAK_SIZE") or "1024x700"
    log(f"seed {seed} (replay: SOAK_SEED={seed}), {minutes:g} min, rigs: " + " ".join(map(os.path.basename, rigs)))
    soak = Soak(minutes, rigs, os.environ["KINEMA_BIN"], out, seed, size, warmup)
    soak.current_rig = rigs[0]
    try:
        soak.run()
    except Failure as failure:
        soak.summary()
        log(f"FAIL (seed {seed}): {failure}")
        sys.exit(1)
    soak.summary()
    log(f"PASS (seed {seed})")


if __name__ == "__main__":
    main()
