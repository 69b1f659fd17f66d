#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Every name a shipped board file (resources/hal/*-mesa-*.hal) gives halcmd is one that exists.

A board file cannot be loaded here (no card), and a misspelt hostmot2 name aborts it only on
the lab's machine, mid-file, with the drives half wired. So the names are checked against what
documents them, read at test time from the installed LinuxCNC:

  hm2_...     the name patterns of hostmot2(9) (modules, watchdog, functions, the config
              string's keys), sserial(9) (smart-serial ports and devices: the 7i77's pins and
              parameters with their documented index ranges) and hm2_eth(9) (its pins and
              parameters, the boards it drives);
  nacelle...  the pins, parameters and function of Nacelle's component for the loaded robot;
  the rest    the pins and functions of each loaded HAL component in its man page (and2(9)...).

And the rules those pages state: a smart-serial channel a name uses is enabled in its
sserial_port_N string (a lowercase x disables it), a module instance is below the config's
num_<module>s, the board type is one the driver drives, a net joins pins of one type.
The check first proves it catches what it is for (a misspelt parameter, the disabled analog
channel of issue 34, ...) on mutated copies of the shipped files.

Usage: board_file_names_test.py SOURCE_DIR [FILE.hal ...]   (files: check those instead)
Exit 0 all names known, 1 a name is not, 77 (skip) hostmot2(9) is not installed.
"""

import glob
import gzip
import os
import re
import shlex
import subprocess
import sys

SKIP = 77

# ---------------------------------------------------------------------------------------------
# Man pages: the roff source, read where `man -w` finds it (or Debian's place for it), so the
# check needs no man-db and is not at the mercy of the renderer's hyphenation.


def man_source(name):
    paths = []
    try:
        found = subprocess.run(["man", "-w", "9", name], capture_output=True, text=True,
                               check=False)
        paths += [p for p in found.stdout.split() if p]
    except OSError:
        pass
    paths += [f"/usr/share/man/man9/{name}.9.gz", f"/usr/share/man/man9/{name}.9"]
    for path in paths:
        if os.path.isfile(path):
            opener = gzip.open if path.endswith(".gz") else open
            with opener(path, "rt", encoding="utf-8", errors="replace") as f:
                return f.read()
    return None


def deroff(line):
    """One roff line as text: requests' arguments kept, font changes and escapes removed."""
    line = re.sub(r"^\.(B|I|BR|IR|RB|BI|IB|RI)\s+", "", line)
    line = re.sub(r"\\f(\[[^\]]*\]|\(..|.)", "", line)
    line = line.replace("\\-", "-").replace("\\&", "").replace("\\e", "\\")
    line = re.sub(r"\\\(..", "", line)
    return line.strip()


# ---------------------------------------------------------------------------------------------
# Documented names as patterns. A template's placeholders become regular expressions as the
# pages define them: <Instance> "a two-digit number", <IONum> "a three-digit number", N / NN
# the digits of an index, <BoardType> a board, <PortNum>.<ChanNum> a smart-serial channel.

PLACEHOLDERS = [
    (r"<BoardType>|XXXX", r"(?P<board>[0-9a-z]+)"),
    (r"<BoardNum>", r"(?P<boardnum>\d+)"),
    (r"<Instance>", r"(?P<instance>\d\d)"),
    (r"<IONum>", r"\d\d\d"),
    (r"<PortNum>", r"(?P<port>\d)"),
    (r"<ChanNum>", r"(?P<chan>\d)"),
    (r"<NN>|NN|MM", r"\d\d"),
    (r"N", r"\d+"),
    (r"<[A-Za-z]+>", r"[A-Za-z0-9_-]+"),
]


class Pattern:
    """One documented name: its template, where the page says it, and what the page adds."""

    def __init__(self, template, source, hal_type=None, ranges=None, module=None,
                 device=None, doc_chan=None, pin=None, kind=None):
        self.template = template
        self.source = source
        self.hal_type = hal_type
        self.ranges = ranges or {}   # a placeholder of the name's last part -> (lo, hi)
        self.module = module         # hostmot2 module (its instance is < num_<module>s)
        self.device = device         # smart-serial device (7i77, ...)
        self.doc_chan = doc_chan     # the channel the page shows the name on
        self.pin = pin               # the device's pin or parameter, its template
        self.kind = kind             # "pin", "parameter" or "function"
        self.regex = re.compile(self._regex())

    def _regex(self):
        out, text, used, index = [], self.template, set(), 0
        while text:
            for placeholder, regex in PLACEHOLDERS:
                m = re.match(placeholder, text)
                if m:
                    token = m.group(0)
                    if token in self.ranges:
                        regex = rf"(?P<r{index}>{regex})"
                        self.ranges[f"r{index}"] = self.ranges.pop(token)
                        index += 1
                    groups = re.findall(r"\?P<(\w+)>", regex)
                    if any(g in used for g in groups):  # a second <BoardType>: same shape
                        regex = re.sub(r"\?P<\w+>", "?:", regex)
                    used.update(groups)
                    out.append(regex)
                    text = text[len(token):]
                    break
            else:
                out.append(re.escape(text[0]))
                text = text[1:]
        return "".join(out)

    def match(self, name):
        m = self.regex.fullmatch(name)
        if not m:
            return None
        for group, (lo, hi) in self.ranges.items():
            if group in m.groupdict() and not lo <= int(m.group(group)) <= hi:
                return None
        return m


ITEM = re.compile(r"^\((?P<type>bit|float|s32|u32|s64|u64|port)[ ,]+(?P<dir>[\w/]+)\)\s+"
                  r"(?P<rest>.*)$")
NAME = re.compile(r"^[A-Za-z0-9_<>.\-]+$")


def item_names(rest):
    """The names an item line documents: "a, b, and c: text" -> [a, b, c]; the name ends at a
    colon, a sentence's full stop or a parenthesis ("timer-number (default: -1)")."""
    head = re.split(r":\s|:$|\.\s|\s\(", rest)[0]
    names = []
    for part in re.split(r",|&|\band\b", head):
        part = part.strip().rstrip(".")
        if part and NAME.match(part):
            names.append(part)
    return names


def ranges_of(rest):
    """ "(NN = 0 to 31)" after an item's colon: the index range of that placeholder."""
    found = {}
    for token, lo, hi in re.findall(r"\((\w+) = (\d+) to (\d+)\)", rest):
        found[token] = (int(lo), int(hi))
    return found


def sections(roff):
    """(section title, [deroffed lines]) for each .SH / .SS of a page."""
    title, lines, out = "", [], []
    for raw in roff.splitlines():
        m = re.match(r"^\.S[HS]\s+(.*)$", raw)
        if m:
            out.append((title, lines))
            title, lines = deroff(m.group(1)).strip('"'), []
        elif raw.startswith(".") and not re.match(r"^\.(B|I|BR|IR|RB|BI|IB|RI)\s", raw):
            continue  # .TP, .br, .EX ...: layout only
        else:
            lines.append(deroff(raw))
    out.append((title, lines))
    return out


HM2_TEMPLATE = re.compile(r"hm2_<BoardType>\.<BoardNum>(?:\.[A-Za-z0-9_<>\-]+)*")


def hostmot2_patterns(roff):
    """hostmot2(9): each module's names (relative to the "names like" prefix of its section,
    or whole), the functions, and the config string's keys."""
    patterns, config_keys = [], set()
    for title, lines in sections(roff):
        prefix, kind = None, "pin"
        for line in lines:
            if title == "config modparam":
                m = re.match(r"^\[(\w+?)(=\S*)?\]$", line)
                if m:
                    config_keys.add(re.sub(r"_\d$", "_N", m.group(1)))
            if title == "FUNCTIONS" and re.fullmatch(r"hm2_<BoardType>\.<BoardNum>\.[\w-]+",
                                                     line):
                patterns.append(Pattern(line, "hostmot2(9) FUNCTIONS", kind="function"))
                continue
            if re.match(r"^Pins:?$", line):
                kind = "pin"
            elif re.match(r"^Parameters:?$", line):
                kind = "parameter"
            m = ITEM.match(line)
            if not m:
                if prefix is None:
                    t = HM2_TEMPLATE.search(line)
                    if t and t.group(0).count(".") >= 2:
                        prefix = t.group(0)
                continue
            for name in item_names(m.group("rest")):
                if name.startswith("hm2_"):
                    template = name
                elif prefix is not None:
                    template = f"{prefix}.{name}"
                else:
                    continue
                module = None
                mm = re.match(r"hm2_<BoardType>\.<BoardNum>\.(\w+)\.<Instance>", template)
                if mm:
                    module = mm.group(1)
                patterns.append(Pattern(template, f"hostmot2(9) \"{title}\"", m.group("type"),
                                        module=module, kind=kind))
    return patterns, config_keys


# Where sserial(9) and the driver it documents disagree, the driver is what halcmd meets: the
# page's port pins run_state and error-count are created as port_state and fault-count
# (LinuxCNC 2.9 sserial.c, hm2_sserial_setup_channel). The documented names are refused, the
# created ones accepted; an entry whose documented name leaves the page is reported, not used.
SSERIAL_RENAMES = {".run_state": ".port_state", ".error-count": ".fault-count"}


def sserial_patterns(roff, notes):
    """sserial(9): the per-port pins and each device's pins and parameters, named
    hm2_<BoardType>.<BoardNum>.<device>.<PortNum>.<ChanNum>.<pin> as the page says."""
    patterns, seen = [], set()
    for title, lines in sections(roff):
        kind = "pin"
        port_prefix = ".sserial.port-N"
        for line in lines:
            if re.match(r"^Pins:?$", line):
                kind = "pin"
            elif re.match(r"^Parameters:?$", line):
                kind = "parameter"
            m = ITEM.match(line)
            if not m:
                continue
            rest = m.group("rest")
            for name in item_names(rest):
                if not name.startswith("."):
                    continue
                if title == "PORTS":
                    if not name.startswith(".sserial."):
                        seen.add(name)
                        if name in SSERIAL_RENAMES:
                            name = SSERIAL_RENAMES[name]
                        name = port_prefix + name
                    patterns.append(Pattern("hm2_<BoardType>.<BoardNum>" + name,
                                            "sserial(9) PORTS", m.group("type"), kind=kind))
                    continue
                d = re.match(r"^\.(\w+)\.(\d)\.(\d)\.(.+)$", name)
                if not d:
                    continue
                device, chan, pin = d.group(1), int(d.group(3)), d.group(4)
                template = f"hm2_<BoardType>.<BoardNum>.{device}.<PortNum>.<ChanNum>.{pin}"
                patterns.append(Pattern(template, f"sserial(9) \"{title}\"", m.group("type"),
                                        ranges=ranges_of(rest.split(":", 1)[-1]),
                                        device=device, doc_chan=chan, pin=pin, kind=kind))
    for documented in SSERIAL_RENAMES:
        if documented not in seen:
            notes.append(f"sserial(9) no longer documents {documented}: drop it from "
                         "SSERIAL_RENAMES")
    return patterns


def hm2_eth_patterns(roff):
    """hm2_eth(9): its own pins and parameters, and the boards it drives."""
    patterns, boards = [], set()
    for title, lines in sections(roff):
        for line in lines:
            b = re.search(r"The supported boards are: (.*)$", line)
            if b:
                boards |= {x.strip().rstrip(".").lower() for x in b.group(1).split(",")}
            m = ITEM.match(line)
            if m:
                for name in item_names(m.group("rest")):
                    if name.startswith("hm2_"):
                        patterns.append(Pattern(name, f"hm2_eth(9) {title}", m.group("type"),
                                                kind="parameter" if "PARAM" in title else "pin"))
    return patterns, boards


def component_page(roff):
    """A halcompile man page (and2(9), ...): the component's instance template ("and2.N"), its
    functions relative to an instance ("" for "and2.N", ".update" for "x.N.update"), and its
    pins and parameters relative to an instance, as patterns ("in-MM" of logic(9))."""
    base, functions, pins = None, [], []
    for title, lines in sections(roff):
        for line in lines:
            if title == "FUNCTIONS":
                m = re.match(r"^([\w-]+)\.N((?:\.[\w-]+)?)(?:\s|$)", line)
                if m:
                    base = base or m.group(1)
                    functions.append(m.group(2))
            if title in ("PINS", "PARAMETERS"):
                m = re.match(r"^([\w-]+)\.N\.([\w.-]+)\s+(bit|float|s32|u32|s64|u64)\b", line)
                if m:
                    base = base or m.group(1)
                    pins.append(Pattern(m.group(2), f"{title}", m.group(3)))
    return base, functions, pins


# ---------------------------------------------------------------------------------------------
# Nacelle's component. Its names are made at run time from pin tables in
# app/hal/nacelle_component.cpp ("<kind>.<N>.<suffix>"), the robot's own (its amplifier kind,
# command and position pins) from its module, rt/host/<robot>_module.cpp, so they are written
# out here as the README's pin table gives them; each must still be a string literal of those
# files, so a rename there fails this test instead of passing unseen.

NACELLE_MACHINE_PINS = {"estop-ok": "bit", "enabled": "bit", "fault": "bit", "watchdog": "bit",
                        "state": "s32", "overruns": "u32"}
NACELLE_AMPLIFIER_PINS = {"velocity-fb": "float", "amp-enable": "bit", "amp-ready": "bit",
                          "amp-fault": "bit", "amp-fault-reset": "bit", "position-scale": "float",
                          "position-offset": "float", "command-scale": "float",
                          "limit-min": "bit", "limit-max": "bit"}
NACELLE_ROBOTS = {  # robot= : the amplifier kind, how many, its command and position pins
    "archi": ("drive", 4, {"force-cmd": "float", "position-fb": "float"}),
    "dextar": ("motor", 2, {"torque-cmd": "float", "angle-fb": "float", "home-sw": "bit",
                            "index-enable": "bit"}),
}
NACELLE_FUNCTION = "nacelle.update"


def nacelle_names(source_dir, robot, errors):
    path = os.path.join(source_dir, "app", "hal", "nacelle_component.cpp")
    module = os.path.join(source_dir, "rt", "host", f"{robot}_module.cpp")
    literals = set()
    for source in (path, module):
        with open(source, encoding="utf-8") as f:
            literals |= set(re.findall(r'"([^"\\]*)"', f.read()))
    path = f"{path} or {module}"
    kind, count, own = NACELLE_ROBOTS[robot]
    for word in [*NACELLE_MACHINE_PINS, *NACELLE_AMPLIFIER_PINS, *own, kind, NACELLE_FUNCTION]:
        if word not in literals:
            errors.append(f"{path}: no longer names \"{word}\": update this test's list")
    names = {f"nacelle.{s}": t for s, t in NACELLE_MACHINE_PINS.items()}
    for n in range(1, count + 1):
        for s, t in {**NACELLE_AMPLIFIER_PINS, **own}.items():
            names[f"nacelle.{kind}.{n}.{s}"] = t
    return names


# ---------------------------------------------------------------------------------------------
# The check of one file.


class Docs:
    def __init__(self, source_dir):
        self.source_dir = source_dir
        self.notes = []
        hostmot2 = man_source("hostmot2")
        if hostmot2 is None:
            self.available = False
            return
        self.available = True
        self.hm2, self.config_keys = hostmot2_patterns(hostmot2)
        sserial = man_source("sserial")
        self.hm2 += sserial_patterns(sserial, self.notes) if sserial else []
        eth = man_source("hm2_eth")
        eth_patterns, self.eth_boards = hm2_eth_patterns(eth) if eth else ([], set())
        self.hm2 += eth_patterns
        self.components = {}

    def component(self, name):
        if name not in self.components:
            roff = man_source(name)
            self.components[name] = component_page(roff) if roff else None
        return self.components[name]


def tokens_of(text):
    for number, raw in enumerate(text.splitlines(), 1):
        try:
            words = shlex.split(raw, comments=True)
        except ValueError as e:
            yield number, raw, None, str(e)
            continue
        if words:
            yield number, raw, words, None


def loadrt_args(words):
    args = {}
    for word in words[2:]:
        key, _, value = word.partition("=")
        args[key] = value
    return args


def check_text(text, label, docs):
    """The errors of one board file's text: "label:line: what"."""
    errors = []
    instances = {}         # a loaded component's instance name -> its pins (patterns)
    functions, threads = set(), set()
    nacelle = {}
    config, boards, driver = {}, set(), None
    sserial_modes = {}
    channel_offsets = {}   # (device, port) -> (channel offset, where, name) of its first name
    net_types = {}         # signal -> (type, first pin)
    uses = []              # (line number, command, name, signal or None)

    for number, raw, words, problem in tokens_of(text):
        where = f"{label}:{number}"
        if problem:
            errors.append(f"{where}: halcmd cannot read this line ({problem})")
            continue
        command = words[0]
        if command == "loadrt":
            component = words[1]
            args = loadrt_args(words)
            if component == "nacelle":
                robot = args.get("robot", "")
                if robot not in NACELLE_ROBOTS:
                    errors.append(f"{where}: loadrt nacelle robot={robot}: not archi or dextar")
                    continue
                nacelle = nacelle_names(docs.source_dir, robot, errors)
                functions.add(NACELLE_FUNCTION)
            elif component == "threads":
                threads |= {v for k, v in args.items() if re.fullmatch(r"name[123]", k)}
            elif component == "hostmot2":
                pass
            elif component.startswith("hm2_"):
                driver = component
                if component != "hm2_eth":
                    errors.append(f"{where}: {component}: this check reads hm2_eth(9) only")
                ips = [ip for ip in args.get("board_ip", "").split(",") if ip]
                boards = set(range(max(len(ips), 1)))
                for entry in args.get("config", "").split():
                    key, _, value = entry.partition("=")
                    general = re.sub(r"_\d$", "_N", key)
                    if general not in docs.config_keys:
                        errors.append(f"{where}: config key {key}: not in hostmot2(9) "
                                      "\"config modparam\"")
                        continue
                    config[key] = value
                    m = re.fullmatch(r"sserial_port_(\d)", key)
                    if m:
                        if not re.fullmatch(r"[0-9x]{1,8}", value):
                            errors.append(f"{where}: {key}={value}: one digit (a mode) or x "
                                          "(disabled) per channel, hostmot2(9); hostmot2 "
                                          "reads only a lowercase x")
                        sserial_modes[int(m.group(1))] = value
            else:
                page = docs.component(component)
                if page is None:
                    errors.append(f"{where}: loadrt {component}: no man page {component}(9)")
                    continue
                base, page_functions, pins = page
                if "names" in args:
                    names = args["names"].split(",")
                else:
                    names = [f"{base or component}.{i}"
                             for i in range(int(args.get("count", "1")))]
                for name in names:
                    instances[name] = pins
                    functions.update(name + suffix for suffix in page_functions)
            continue
        if command in ("start", "stop", "loadusr", "unload"):
            continue
        if command == "addf":
            if len(words) < 3 or words[2] not in threads:
                errors.append(f"{where}: addf needs a function and a thread made by loadrt "
                              "threads")
            uses.append((number, "addf", words[1], None))
            continue
        if command in ("setp", "getp"):
            uses.append((number, command, words[1], None))
            continue
        if command == "net":
            signal = words[1]
            for name in words[2:]:
                if name not in ("=>", "<=", "<=>"):
                    uses.append((number, "net", name, signal))
            continue
        if command in ("sets", "gets"):
            continue
        errors.append(f"{where}: {command}: a halcmd command this check does not know")

    for number, command, name, signal in uses:
        where = f"{label}:{number}"
        hal_type = None
        if command == "addf":
            if name in functions:
                continue
            if not name.startswith("hm2_"):
                errors.append(f"{where}: addf {name}: no loaded component exports it")
                continue
        if name.startswith("hm2_"):
            hal_type = check_hm2(name, command, where, docs, config, boards, driver,
                                 sserial_modes, channel_offsets, errors)
        elif name.startswith("nacelle."):
            if name not in nacelle:
                errors.append(f"{where}: {name}: not a pin or parameter of the nacelle "
                              "component as this file loads it (robot=)")
                continue
            hal_type = nacelle[name]
        else:
            instance, _, pin = name.rpartition(".")
            while instance and instance not in instances:
                instance, _, head = instance.rpartition(".")
                pin = f"{head}.{pin}"
            known = [p for p in instances.get(instance, []) if p.match(pin)]
            if not known:
                errors.append(f"{where}: {name}: not a pin of any component this file loads "
                              "(its man page's PINS)")
                continue
            hal_type = known[0].hal_type
        if signal is not None and hal_type is not None:
            first = net_types.setdefault(signal, (hal_type, name))
            if first[0] != hal_type:
                errors.append(f"{where}: net {signal}: {name} is {hal_type}, {first[1]} is "
                              f"{first[0]}: a signal has one type")
    return errors


def check_hm2(name, command, where, docs, config, boards, driver, sserial_modes,
              channel_offsets, errors):
    if driver is None:
        errors.append(f"{where}: {name}: no hm2 board driver loaded before it")
        return None
    for pattern in docs.hm2:
        if (command == "addf") != (pattern.kind == "function"):
            continue
        m = pattern.match(name)
        if not m:
            continue
        groups = m.groupdict()
        board = groups.get("board")
        if driver == "hm2_eth" and board is not None and board not in docs.eth_boards:
            errors.append(f"{where}: {name}: hm2_eth(9) drives no board {board} "
                          f"({', '.join(sorted(docs.eth_boards))})")
        if groups.get("boardnum") is not None and int(groups["boardnum"]) not in boards:
            errors.append(f"{where}: {name}: board {groups['boardnum']}, but board_ip names "
                          f"{len(boards)}")
        if pattern.module and groups.get("instance") is not None:
            limit = config.get(f"num_{pattern.module}s")
            if limit is not None and int(limit) >= 0 and int(groups["instance"]) >= int(limit):
                errors.append(f"{where}: {name}: num_{pattern.module}s={limit} enables "
                              f"{pattern.module}s 00-{int(limit) - 1:02d} only (hostmot2(9))")
        if pattern.device:
            check_channel(name, pattern, int(groups["port"]), int(groups["chan"]), where,
                          docs, sserial_modes, channel_offsets, errors)
        return pattern.hal_type
    near = [p.template for p in docs.hm2 if p.regex.fullmatch(name) and p.ranges]
    why = f" (outside the index range {near[0]} documents)" if near else ""
    for documented, created in SSERIAL_RENAMES.items():
        if name.endswith(documented):
            why = f" (sserial(9) says {documented[1:]}, but sserial.c creates {created[1:]})"
    errors.append(f"{where}: {name}: not a name hostmot2(9), sserial(9) or hm2_eth(9) "
                  f"documents{why}")
    return None


def check_channel(name, pattern, port, chan, where, docs, sserial_modes, channel_offsets,
                  errors):
    """A device's name is on an enabled channel, and on its own channel: sserial(9) shows each
    pin on a channel (the 7i77's field I/O on one, its analog side on the next); a parameter
    named <pin>-<word> (analogout0-scalemax) is that pin's and sits on its channel, as the
    driver names it (sserial.c: "<channel>.<pin>-scalemax"), even where the page prints it on
    another. All of one device's names in a file must then be shifted by the same channel
    offset from the page's."""
    modes = sserial_modes.get(port)
    if modes is None:
        errors.append(f"{where}: {name}: smart-serial port {port} has no sserial_port_{port} "
                      "in the config string")
    elif chan < len(modes) and modes[chan] == "x":
        errors.append(f"{where}: {name}: sserial_port_{port}={modes} disables channel {chan} "
                      f"(character {chan + 1} is x, hostmot2(9)): the pin does not exist")
    home, owner = pattern.doc_chan, pattern.pin
    base = pattern.pin
    while pattern.kind == "parameter" and "-" in base:
        base = base.rsplit("-", 1)[0]
        owners = [p for p in docs.hm2 if p.device == pattern.device and p.pin == base
                  and p.kind == "pin"]
        if owners:
            home, owner = owners[0].doc_chan, base
            break
    offset = chan - home
    first = channel_offsets.setdefault((pattern.device, port), (offset, where, name))
    if first[0] != offset:
        errors.append(f"{where}: {name}: on channel {chan}, but {first[2]} ({first[1]}) puts "
                      f"this {pattern.device} where {pattern.pin} is on channel "
                      f"{home + first[0]} (sserial(9) shows {owner} on channel {home}, the "
                      "device's first being 0)")


# ---------------------------------------------------------------------------------------------
# The self-check: what the check is for, on mutated copies of the shipped files. Each mutation
# must make the check fail, naming the expected text.

MUTATIONS = [
    ("archi-mesa-7i77.hal", "analogout0-scalemax", "analogout0-scalemx", "analogout0-scalemx"),
    ("archi-mesa-7i77.hal", "sserial_port_0=00xxxx", "sserial_port_0=0xxxxx",
     "disables channel 1"),
    ("archi-mesa-7i77.hal", "sserial_port_0=00xxxx", "sserial_port_0=00XXXX",
     "lowercase x"),
    ("archi-mesa-7i77.hal", "watchdog.has_bit", "watchdog.has-bit", "watchdog.has-bit"),
    ("archi-mesa-7i77.hal", "watchdog.timeout_ns", "watchdog.timeout-ns", "timeout-ns"),
    ("archi-mesa-7i77.hal", "port-0.port_state", "port-0.run_state", "run_state"),
    ("archi-mesa-7i77.hal", "0.0.input-08", "0.0.input-32", "input-32"),
    ("archi-mesa-7i77.hal", "encoder.03.position", "encoder.04.position", "num_encoders=4"),
    ("archi-mesa-7i77.hal", "7i77.0.1.analogout2-maxlim", "7i77.0.0.analogout2-maxlim",
     "channel"),
    ("archi-mesa-7i77.hal", "nacelle.drive.4.force-cmd", "nacelle.drive.5.force-cmd",
     "nacelle.drive.5.force-cmd"),
    ("archi-mesa-7i77.hal", "=> nacelle.estop-ok", "=> nacelle.state", "a signal has one type"),
    ("archi-mesa-7i77.hal", "estop-and-link.in1", "estop-and-link.in2", "estop-and-link.in2"),
    ("archi-mesa-7i77.hal", "addf hm2_7i92.0.read ", "addf hm2_7i92.0.raed ", "raed"),
    ("archi-mesa-7i77.hal", "hm2_7i92.0.packet-error-exceeded", "hm2_7i92.0.packet-errors",
     "packet-errors"),
    ("dextar-mesa-7i77.hal", "nacelle.motor.2.angle-fb", "nacelle.drive.2.angle-fb",
     "nacelle.drive.2.angle-fb"),
    ("dextar-mesa-7i77.hal", "hm2_7i92.0.encoder.01.scale", "hm2_7i99.0.encoder.01.scale",
     "no board 7i99"),
]


def self_check(files, docs):
    failures = []
    texts = {os.path.basename(f): open(f, encoding="utf-8").read() for f in files}
    for base, old, new, expected in MUTATIONS:
        if base not in texts:
            continue
        if old not in texts[base]:
            failures.append(f"self-check: {base} has no '{old}' to mutate: update MUTATIONS")
            continue
        mutated = texts[base].replace(old, new, 1)
        errors = check_text(mutated, f"{base} ('{old}' -> '{new}')", docs)
        if not any(expected in e for e in errors):
            failures.append(f"self-check: '{old}' -> '{new}' in {base} was not caught "
                            f"(expected an error naming '{expected}'; got {errors})")
    return failures


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    source_dir = argv[1]
    docs = Docs(source_dir)
    if not docs.available:
        print("hostmot2(9) is not installed (linuxcnc-uspace): skipped")
        return SKIP
    shipped = sorted(glob.glob(os.path.join(source_dir, "resources", "hal", "*-mesa-*.hal")))
    files = argv[2:] or shipped
    if not files:
        print("no board files (resources/hal/*-mesa-*.hal)")
        return 1
    if not docs.hm2 or not docs.config_keys or not docs.eth_boards:
        print("the man pages gave no name patterns: their format changed, update this test")
        return 1
    failures = self_check(shipped, docs)
    for f in files:
        with open(f, encoding="utf-8") as text:
            inside = os.path.abspath(f).startswith(os.path.abspath(source_dir) + os.sep)
            failures += check_text(text.read(), os.path.relpath(f, source_dir) if inside else f,
                                   docs)
    for note in docs.notes:
        print(f"note: {note}")
    for failure in failures:
        print(failure)
    if failures:
        return 1
    print(f"board files: every name in {', '.join(os.path.basename(f) for f in files)} is "
          f"documented ({len(docs.hm2)} hm2 name patterns from hostmot2(9), sserial(9), "
          f"hm2_eth(9)); {len(MUTATIONS)} mutations caught")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
