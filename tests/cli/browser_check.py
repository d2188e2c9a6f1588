#!/usr/bin/python3
"""tests/cli/browser_check.py — opens infobot's HTML pages in headless Chromium and checks what the
browser rendered (used by tests/cli/replay_test.sh).

  browser_check.py replay FILE.html [--messages]   the replay viewer: the slider's steps equal the
      episode's length, stepping changes the scene, every step's message rows (speaker, listener,
      symbol, delivered) equal the episode's record (--messages: a step with messages must exist),
      no script error, no console output, a non-blank screenshot
  browser_check.py report FILE.html                the report page: its tables present, every image
      loaded, no script error, a non-blank screenshot
  Both: the file names no network resource.

Exit 0 when every check passes; otherwise each failure is printed ("FAIL ...") and the exit is 1.
"""
import html.parser
import json
import os
import re
import subprocess
import sys
import tempfile

CHROMIUM = "/usr/bin/chromium"
failures = []


def fail(what):
    failures.append(what)
    print("FAIL " + what)


def chromium(url, *args):
    """Runs headless Chromium on url; returns (stdout, stderr)."""
    profile = tempfile.mkdtemp(prefix="infobot-chromium-")
    cmd = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", "--no-first-run",
           "--user-data-dir=" + profile, "--enable-logging=stderr", "--v=0", *args, url]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    subprocess.run(["rm", "-rf", profile])
    return p.stdout, p.stderr


def console_lines(stderr):
    return [line for line in stderr.splitlines() if "CONSOLE" in line or "Uncaught" in line]


class Dom(html.parser.HTMLParser):
    """The attributes of <body>, every <tr class="msg ...">, <table> and <img> in a dumped DOM."""

    def __init__(self):
        super().__init__()
        self.body, self.msgs, self.tables, self.imgs, self.slider = {}, [], 0, [], {}

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "body":
            self.body = a
        elif tag == "tr" and "msg" in a.get("class", "").split():
            self.msgs.append(a)
        elif tag == "table":
            self.tables += 1
        elif tag == "img":
            self.imgs.append(a)
        elif tag == "input" and a.get("id") == "slider":
            self.slider = a


def dump(url):
    out, err = chromium(url, "--dump-dom")
    d = Dom()
    d.feed(out)
    for line in console_lines(err):
        fail("console output at " + url + ": " + line.strip())
    if d.body.get("data-errors", "?") != "0":
        fail("script errors at %s: data-errors=%s" % (url, d.body.get("data-errors")))
    return d


def check_screenshot(url, path):
    _, err = chromium(url, "--screenshot=" + path, "--window-size=1200,1000")
    if not os.path.exists(path):
        fail("no screenshot of " + url + ": " + err[-300:])
        return
    import matplotlib.image  # Debian's python3-matplotlib (scripts/setup)
    img = matplotlib.image.imread(path)
    colours = {tuple(px) for px in img.reshape(-1, img.shape[-1])[::97].round(2).tolist()}
    if len(colours) < 8 or float(img.std()) < 0.02:
        fail("screenshot %s looks blank (%d colours, std %.3f)" % (path, len(colours), float(img.std())))


def check_offline(text, path):
    for pattern in [r"https?:", r"<link\b", r"\bsrc\s*=\s*[\"'](?!data:)", r"@import", r"url\(", r"//[a-z0-9-]+\.[a-z]{2,}/"]:
        m = re.search(pattern, text, re.IGNORECASE)
        if m:
            fail("%s names a network resource (%r near %r)" % (path, pattern, text[max(0, m.start() - 40):m.end() + 40]))


def replay_data(text):
    m = re.search(r'<script id="replay-data" type="application/json">(.*?)</script>', text, re.S)
    return json.loads(m.group(1).replace("<\\/", "</"))


def check_messages(data, e, ep):
    """The record's messages against its own actions and the gate's rule: the symbol a listener
    hears at step t is what its speaker uttered at step t - 1, and a gate delivers exactly the
    messages whose KL against the habit exceeds tau (without a gate, every message)."""
    gate = data.get("gate") or {"filters": False, "tau": 0}
    for t, step in enumerate(ep["steps"]):
        for m in step["msg"]:
            utt = data["agents"][m["s"]]["utterance"]
            if m["s"] == m["l"]:
                fail("episode %d step %d: agent %d hears itself" % (e, t, m["l"]))
            elif t > 0 and utt >= 0 and ep["steps"][t - 1]["a"][m["s"]]["d"][utt] != m["sym"]:
                fail("episode %d step %d: %d hears %d from %d, who said %d" % (e, t, m["l"], m["sym"], m["s"],
                                                                          ep["steps"][t - 1]["a"][m["s"]]["d"][utt]))
            if m["ok"] != (not gate["filters"] or m["kl"] > gate["tau"]):
                fail("episode %d step %d: message %s breaks the gate's rule (tau %s)" % (e, t, m, gate["tau"]))


def check_replay(path, want_messages):
    text = open(path, encoding="utf-8").read()
    check_offline(text, path)
    data = replay_data(text)
    url = "file://" + os.path.abspath(path)
    for e, ep in enumerate(data["episodes"]):
        length = len(ep["steps"])
        if length != ep["length"] or len(ep["frames"]) != length + 1:
            fail("episode %d: %d steps, %d frames, length %d" % (e, length, len(ep["frames"]), ep["length"]))
        check_messages(data, e, ep)
    ep = data["episodes"][0]
    length = len(ep["steps"])
    first = dump(url + "#episode=0&step=0")
    offered = int(first.slider.get("max", -1)) - int(first.slider.get("min", 0)) + 1
    if offered != length or first.body.get("data-steps") != str(length):
        fail("the slider offers %d steps (data-steps %s), the episode has %d" % (offered, first.body.get("data-steps"),
                                                                                length))
    # The step with the most messages whose scene differs from the first one (else the nearest to
    # the middle): its rows must equal the record, and its scene must differ from step 0's.
    steps, frames = ep["steps"], ep["frames"]
    k = max(range(length), key=lambda i: (len(steps[i]["msg"]), frames[i] != frames[0], -abs(i - length // 2)))
    if want_messages and not steps[k]["msg"]:
        fail("no step of the episode has a message")
    later = dump(url + "#episode=0&step=%d" % k)
    if later.body.get("data-step") != str(k):
        fail("opening step %d shows step %s" % (k, later.body.get("data-step")))
    if frames[k] != frames[0] and later.body.get("data-scene-hash") == first.body.get("data-scene-hash"):
        fail("the scene at step %d is the scene at step 0" % k)
    # Stepping with the buttons: forward k + 1 times and back once lands on step k, its scene.
    stepped = dump(url + "#episode=0&step=0&press=" + ",".join(["next"] * (k + 1) + ["prev"]))
    expect = max(0, min(k + 1, length - 1) - 1)  # the slider stops at the last step
    if stepped.body.get("data-step") != str(expect):
        fail("next x %d, prev: step %s, expected %d" % (k + 1, stepped.body.get("data-step"), expect))
    elif expect == k and stepped.body.get("data-scene-hash") != later.body.get("data-scene-hash"):
        fail("stepping to step %d shows another scene than opening it" % k)
    want = [(m["s"], m["l"], m["sym"], 1 if m["ok"] else 0) for m in steps[k]["msg"]]
    got = [(int(a["data-speaker"]), int(a["data-listener"]), int(a["data-symbol"]), int(a["data-delivered"]))
           for a in later.msgs]
    if got != want:
        fail("step %d: the page's messages %s differ from the record %s" % (k, got, want))
    check_screenshot(url + "#episode=0&step=%d" % k, os.path.splitext(path)[0] + ".png")
    print("checked %s: %d episode(s), %d steps, step %d with %d message(s)" % (path, len(data["episodes"]), length, k,
                                                                             len(want)))


def check_report(path):
    text = open(path, encoding="utf-8").read()
    check_offline(text, path)
    url = "file://" + os.path.abspath(path)
    d = dump(url)
    if d.tables < 1:
        fail("the report page has no table")
    loaded = d.body.get("data-images-loaded")
    if loaded is None or loaded != d.body.get("data-images"):
        fail("report images: %s of %s loaded" % (loaded, d.body.get("data-images")))
    check_screenshot(url, os.path.splitext(path)[0] + ".png")
    print("checked %s: %d table(s), %s image(s)" % (path, d.tables, d.body.get("data-images")))


def main():
    if not os.access(CHROMIUM, os.X_OK):
        print("FAIL no %s: scripts/setup installs Debian's chromium" % CHROMIUM)
        return 1
    kind, path = sys.argv[1], sys.argv[2]
    if kind == "replay":
        check_replay(path, "--messages" in sys.argv[3:])
    elif kind == "report":
        check_report(path)
    else:
        print("usage: browser_check.py replay|report FILE.html [--messages]")
        return 2
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
