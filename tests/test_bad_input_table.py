"""The bad-input contract, part 2: one row per bad input that is not a problem file's value.

Options out of range, numbers quoted as typed, malformed answers and class CSVs, files that are
no regular file or not UTF-8, values beyond what float32/float64 or memory can hold, typos, and
every command's own bad arguments: each row is run through the CLI and held to
:func:`test_bad_input.refused` (exit 2, one located line holding the words given, no traceback,
nothing on stdout), with what the row adds (paths that must not exist, words the line must not
hold, a folder that stays empty).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pytest

from conftest import ROOT
from test_bad_input import (
    DATA,
    FLAGS,
    NUL,
    POINT_P,
    POINT_P_TEXT,
    SPHERE,
    SWEEP,
    Edit,
    File,
    Tmp,
    edit,
    located,
    refused,
    run,
)


@dataclass(frozen=True)
class Case:
    """argv (Edit/File/Tmp made in tmp); "{0}", "{1}", … in pieces or line are their paths."""

    id: str
    argv: tuple
    pieces: tuple[str, ...] = ()
    line: str | None = None
    stdin: bytes | str | None = None
    absent: tuple[int, ...] = ()  # made paths that must not exist afterwards
    not_in: tuple[str, ...] = ()  # words the line must not hold
    quiet_stdout: bool = True
    unlocated: str = ""  # why the line does not start with its place yet (a known fault)
    elsewhere: bool = False  # run in an empty folder, as a student outside the checkout
    warnings: bool = False  # "warning: …" lines come first (a coefficient above 1)
    writes_nothing: bool = False  # run in an empty folder, which stays empty


def point_p_bytes(how):
    return POINT_P_TEXT.encode(how) if how != "nul" else POINT_P_TEXT.encode() + b"\x00"


E02 = "problems/e02-point-p-from-camera.toml"
T02 = "problems/t02-flat-black-phong-lit.toml"
EVAL = ("eval", "--I-a", "0.2", "--k-a", "1", "--k-d", "0.6", "--k-s", "0.4", "--n", "10")
EVAL_N = (*EVAL, "--N", "0,0,1")
EYE_AT_P = ("eval", "--I-a", "0.2", "--k-a", "0.6", "--k-d", "0.6", "--k-s", "0.5", "--n", "50",
            "--N", "0,0,1", "--P", "0,0,-10")
SPOT = "I_L=1 position=0,0,1 spot_direction=0,0,-1 spot_cutoff=90.0000000000000000001"
CHECK = ("check", POINT_P)
P_FLAGS = ("eval", *(x for flag_value in FLAGS.items() for x in flag_value))  # point P
P_ABS = str(ROOT / POINT_P)  # for the rows run in an empty folder
TRIANGLE = str(ROOT / "problems/t01-gouraud-misses-highlight.toml")
STRETCHED = str(ROOT / "problems/e01-scaled-sphere-normal-matrix.toml")


def short(args) -> str:
    """A test id: the file's name, long values by their start and length."""
    return " ".join(Path(a).name if a == P_ABS else a if len(a) < 13 else f"{a[:4]}…({len(a)})"
                    for a in args)

BEYOND = Edit(POINT_P, (("k_d = [0.6, 0.6, 0]", "k_d = [1e300, 0.6, 0]"),
                       ("I_L = [1, 1, 1]", "I_L = [1e300, 1, 1]")))
POSITION = (("V = [0, 0, 10]", ""), ("L = [-10, 0, 0]", "position = [-10, 0, 5]"),
            ("N = [-2, 0, 2]", "N = [-2, 0, 2]\nV = [0, 0, 10]"))
DUPLICATE_COLUMNS = [
    ("id,N_dot_L,N_dot_L", 'column 3 "N_dot_L" repeats column 2 "N_dot_L"'),
    ("id,N_dot_L,n_dot_l", 'column 3 "n_dot_l" repeats column 2 "N_dot_L"'),
    ("id,N_dot_L,N_dot_L_light1", 'column 3 "N_dot_L_light1" repeats column 2 "N_dot_L"'),
    ("id,answer,I", 'column 3 "I" repeats column 2 "answer"'),
    ("id,r,red", 'column 3 "red" repeats column 2 "r"'),
    ("id,answer,r", 'column 2 "answer" and column 3 "r" both hold the final answer'),
    ("id,variant,version", 'column 3 "version" repeats column 2 "variant"'),
    ("student;N_hat;N_hat", 'column 3 "N_hat" repeats column 2 "N_hat"'),
]
TABLE = [
    # Numbers quoted as typed (the tolerance was "0", "inf"; eval's 1e5 was "1E+5").
    *[Case(f"tolerance {t}", (*CHECK, "--answer", "1,1,0", "--tolerance", t), (piece,))
      for t, piece in [
        ("1e-400", "--tolerance 1e-400 is out of range"),
        ("1e400", "--tolerance 1e400 is out of range"),
        ("-1e-400", "--tolerance -1e-400 must be above 0"),
        ("0.0", "--tolerance 0.0 must be above 0"),
        ("nan", "--tolerance nan is not a finite number"),  # nan marked 1,1,0 wrong
        ("inf", "--tolerance inf is not a finite number"),  # inf marked everything right
        ("-inf", "--tolerance -inf is not a finite number"),
        ("abc", "--tolerance abc is not a number"),
    ]],
    Case("eval N 1e5", (*EVAL, "--N", "1e5", "--V", "0,0,1"),
         ("--N is 1e5; give surface normal as [x, y, z].",)),
    Case("eval N '1 2 3'", (*EVAL, "--N", "1 2 3", "--V", "0,0,1"),
         ('--N is the string "1 2 3"; give surface normal',)),
    Case("eval cutoff 90 + 1e-19", (*EVAL, "--N", "0,0,1", "--V", "0,0,1", "--P", "0,0,0",
                                    "--light", SPOT),
         ('--light 1 "spot_cutoff" is 90.0000000000000000001; give an angle from 0 to 90',)),
    Case("eval cutoff 1e2", (*EVAL, "--N", "0,0,1", "--V", "0,0,1", "--light",
                             "I_L=1 L=0,0,1 spot_direction=0,0,-1 spot_cutoff=1e2"),
         ('"spot_cutoff" is 1e2; give an angle',)),
    Case("n 1979-05-27", ("solve", edit("n = 50", "n = 1979-05-27")),
         ('"n" is the date or time 1979-05-27',), not_in=("Decimal(", "datetime")),
    Case("n 1.5e401", ("solve", edit("n = 50", "n = 1.5e401")), ('"n" is of order 1E+401',),
         not_in=("Decimal(", "datetime")),
    # eval's errors name its flags, a file's its sections.
    *[Case(f"eval {message[:30]}", (*EVAL_N, *flags), line=message) for flags, message in [
        (("--V", "0,0,1", "--light", "I_L=1 position=1,2,3"),
         '--light 1 "position" needs the surface point; give --P X,Y,Z.'),
        (("--eye", "0,0,5", "--light", "I_L=1 L=0,1,1"),
         "--eye needs --P; give --P X,Y,Z (the surface point)."),
        (("--eye", "0,0,5", "--P", "0,0,0", "--V", "0,0,1", "--light", "I_L=1 L=0,1,1"),
         "--eye given with --V; give either --V or --eye and --P."),
        (("--light", "I_L=1 L=0,1,1"),
         "phongcalc eval: missing --V; give --V X,Y,Z (toward the eye), or --eye and --P."),
    ]],
    Case("file position without P", ("solve", Edit(POINT_P, POSITION)),
         ('{0}: [[lights]][0] "position" needs the surface point; add "P" to [geometry].',)),
    Case("file eye without P", ("solve", edit("V = [0, 0, 10]", "eye = [0, 0, 5]")),
         ('{0}: [geometry] "eye" needs "P"; add "P" to [geometry] (the surface point).',)),
    Case("file without V", ("solve", edit("V = [0, 0, 10]", "")),
         ('{0}: [geometry] is missing "V"; add "V" to [geometry] (toward the eye), or "eye" '
          'and "P".',)),
    Case("light at P", (*EYE_AT_P, "--eye", "0,0,0", "--light", "I_L=1 position=0,0,-10"),
         ('"position" is at P',)),
    Case("eye at P", (*EYE_AT_P, "--eye", "0,0,-10", "--light", "I_L=1 L=0,0,1"),
         ("--eye is at P",)),
    # Values a problem file may hold but phongcalc cannot draw or show.
    *[Case(f"file {new}", ("solve", edit(old, new)), (piece,)) for old, new, piece in [
        ("n = 50", "n = nan", '"n" is NaN'),
        ("n = 50", 'n = "1e400"', 'the string "1e400"'),
        ("N = [-2, 0, 2]", "N = [-0.0, 0.0, -0.0]", '"N" has zero length'),
        ("[material]", "[material]\nfoo = 1", 'unknown key "foo"'),
    ]],
    Case("compare n 1e308", ("compare", edit("n = 50", "n = 1e308")),
         ('"n" is too large', "give n ≤ 4e307")),  # was OverflowError from float(4n)
    *[Case(f"{command} {new}", (command, edit(old, new), *extra), (what, "32-bit float"))
      for old, new, what in [("n = 50", "n = 1e400", '"n"'), ("n = 50", "n = 1e308", '"n"'),
                             ("k_d = [0.6, 0.6, 0]", "k_d = [1e39, 1, 1]", '"k_d"')]
      for command, extra in [("shader", ()), ("demo", ("--out", Tmp("demo")))]],
    # In view coordinates, the eye at the origin, a light at 3e38 seen from −3e38 is at 6e38.
    Case("shader light beyond float32 from the eye", ("shader", Edit(POINT_P, (
        ("V = [0, 0, 10]", "P = [0, 0, 0]\neye = [-3e38, 0, 1]"),
        ("L = [-10, 0, 0]", "position = [3e38, 0, 1]")))),
         ('{0}: [[lights]][0] "position" is beyond a shader\'s 32-bit float (largest 3.4e38) in '
          "view coordinates",)),
    *[Case(f"{command} sphere {new}", (command, edit(old, new, SPHERE, "s.toml"), *extra),
           (piece,))
      for old, new, piece in [
          ("radius = 1", "radius = 1e308", '"radius" is out of range'),  # solve: N̂·L̂ = nan
          ("radius = 1", "radius = 1e-300", '"radius" is out of range'),  # render: IndexError
          ("center = [0, 0, 0]", "center = [1e308, 0, 0]", '"center" is out of range'),
          ("V = [0, 0, 1]", "eye = [0, 0, 1e308]", '"eye" is out of range'),
          ("V = [0, 0, 1]", "eye = [0, 0, 1e7]", "more than a million radii"),
      ]
      for command, extra in [("solve", ()), ("render", ("--size", "8", "--out", Tmp("s.png")))]],
    Case("sweep to 1e309", ("solve", DATA / "sw.toml"), ('[sweep] "to" is out of range',)),
    Case("render 8192²", ("render", SPHERE, "--size", "8192"), ("GiB",),
         unlocated='says "size 8192 needs …", not "--size 8192" as bench says "--sizes"'),
    Case("bench 8192²", ("bench", "--sizes", "8192"), ("GiB",)),
    # Values a precision cannot hold: solve names the file it was solving first. Known faults:
    # eval's float16 line names no place (no flag), and exact names an internal precision
    # ("mp:363") after the file (mp:50 names the precision as typed); UNLOCATED lets
    # tests/test_fuzz.py meet them.
    *[Case(f"{command} float16 k_s 70000", (*argv, "-p", "float16"),
           ("float16 cannot represent k_s = 70000 (largest 65504); choose a wider precision.",),
           warnings=True, unlocated=why)
      for command, argv, why in [
          ("solve", ("solve", edit("k_s = [0.5, 0.5, 0]", "k_s = [70000, 0.5, 0]")), ""),
          ("eval", ("eval", "--I-a", "0.2", "--k-a", "1", "--k-d", "1", "--k-s", "70000", "--n",
                    "1", "--N", "0,0,1", "--V", "0,0,1", "--light", "I_L=1 L=0,0,1"),
           'names neither --k-s nor --precision')]],
    Case("float16 overflow", ("eval", "--I-a", "0", "--k-a", "0", "--k-d", "300", "--k-s", "0",
                              "--n", "1", "--N", "0,0,1", "--V", "0,0,1", "--light",
                              "I_L=300 L=0,0,1", "-p", "float16"),
         line="float16 overflowed computing the colour; choose a wider precision.",
         warnings=True, unlocated="names neither the flags nor --precision"),
    # float64 says what float16 says of its own overflow (the one loop, Python floats).
    Case("colour beyond float64, float64", ("solve", BEYOND, "-p", "float64"),
         line="{0}: float64 overflowed computing the colour; choose a wider precision.",
         warnings=True),
    *[Case(f"colour beyond float64, {p}", ("solve", BEYOND, "-p", p),
           (f"{shown}: the colour lies beyond float64 (about 1.8e308), the range of the output",),
           warnings=True, unlocated=why)
      for p, shown, why in [("exact", "mp:363", ""),
                            ("mp:50", "mp:50", "")]],
    # Precisions.
    *[Case(f"precision {p}", ("solve", POINT_P, "-p", p), (f'--precision "{p}"',))
      for p in ["mp:0", "mp:abc", "mp:", "float128"]],
    *[Case(f"precision {p}", ("solve", POINT_P, "-p", p), ("from 5 to 10000", "mp:50"))
      for p in ["mp:1", "mp:4", "mp:99999"]],
    # Files that are no regular file, too deep, or not UTF-8.
    Case("deep nesting", ("solve", File("deep.toml", '[problem]\ntitle = "x"\n[ambient]\nI_a = '
                                        + "[" * 3000 + "]" * 3000)), ("nested too deeply",)),
    Case("solve /dev/zero", ("solve", "/dev/zero"), ("not a regular file",)),
    Case("solve a FIFO", ("solve", Tmp("fifo.toml", "fifo")), ("not a regular file",)),
    *[Case(f"{how} {command}", (command, File("p.toml", point_p_bytes(how)), *extra),
           (f"{{0}}: not UTF-8 ({NUL})",))
      for how in ("utf-16-le", "nul")
      for command, extra in [("solve", ()), ("check", ("--answer", "1")), ("shader", ())]],
    *[Case(f"{how} stdin", ("solve", "-"), (f"<stdin>: not UTF-8 ({NUL})",),
           stdin=point_p_bytes(how)) for how in ("utf-16-le", "nul")],
    Case("stdin without [ambient]", ("solve", "-"), line="<stdin>: missing section [ambient]; "
         "add it.", stdin="[problem]\ntitle = 'x'\n", elsewhere=True),
    Case("no such bundled name", ("solve", "q99-nothing"),
         line="q99-nothing: no such file; check the path.", elsewhere=True),
    Case("a path is never a bundled name", ("solve", "other/q08-point-p.toml"),
         ("other/q08-point-p.toml: no such file",), elsewhere=True),
    Case("UTF-16 roster", ("generate", POINT_P, "--roster",
                           File("r.txt", "ana\nben\n".encode("utf-16-be")), "--out", Tmp("v")),
         (f"{{0}}: not UTF-8 ({NUL})",), absent=(1,)),
    # check: answers typed.
    Case("answer 1e400", (*CHECK, "--answer", "1e400"), ('--answer: "1e400" is too large',)),
    *[Case(f"{flag} {text}", (*CHECK, flag, text), (f'{flag}: "{text}" has an empty', "give"))
      for flag, text in [("--answer", "1,,1,0"), ("--answer", "1,1,0,"), ("--answer", ",1,1,0"),
                         ("--answer", "1;;0;0"), ("--answer", "[1, 1, 0,]"),
                         ("--N-dot-L", "0.7,"), ("--N-hat", "-0.7071,,0,0.7071"),
                         ("--diffuse", ",0.42")]],  # '1,,1,0' was read as 1,1,0
    Case("--out without --answers", (*CHECK, "--answer", "1,1,0", "--out", Tmp("r.json")),
         ("--answers",), absent=(0,)),  # was ignored: no report, exit 0
    *[Case(f"check a {section}", ("check", path, "--answer", "1"),
           (f"[{section}] problems cannot be checked",))
      for path, section in [(SWEEP, "sweep"), (SPHERE, "sphere")]],
    # check: the options of one answer (these rows were tests/test_check.py's).
    *[Case(f"check {' '.join(args) or 'nothing'}", (*CHECK, *args), (piece,)) for args, piece in [
        (["--answer", "one"], '--answer: "one" is not an answer'),
        (["--N-hat", "1,2"], "--N-hat: "),
        (["--N-dot-L", "1,2,3"], "--N-dot-L: N̂·L̂ is one number"),
        ([], "nothing to check"),
        (["--answer", "1", "--tolerance", "0"], "--tolerance 0 must be above 0"),
        (["--answers", "a.csv", "--out", "r.txt"], "choose a file ending in .csv or .json"),
    ]],
    # check: a class's CSV and an answer key.
    *[Case(f"CSV {kind}", (*CHECK, "--answers", path), (words,)) for kind, path, words in [
        ("device", "/dev/zero", "not a regular file"),  # read until memory ran out
        ("fifo", Tmp("class.csv", "fifo"), "not a regular file"),  # waited for a writer
        ("folder", Tmp(), "is a directory"), ("missing", Tmp("no.csv"), "no such file")]],
    Case("answer key a FIFO", ("check", Tmp("q-key.csv", "fifo"), "--answers",
                               File("class.csv", "id,answer\ns1,1.04\n")), ("not a regular file",)),
    Case("binary CSV", (*CHECK, "--answers", File("class.csv", b"\xff\xfe\x00id")),
         ("class.csv: not UTF-8",)),  # was UnicodeDecodeError
    *[Case(f"CSV {text!r}", (*CHECK, "--answers", File("class.csv", text)), ("holds no answers",))
      for text in ["", "id,answer\n", "# nothing yet\n"]],  # was "0 of 0 right." and exit 0
    *[Case(f"CSV {codec}", (*CHECK, "--answers", File("u.csv", "id,answer\ns1,1.04\n".encode(
        codec))), (f"{{0}}: not UTF-8 ({NUL})", "save the CSV as UTF-8"))
      for codec in ("utf-16-be", "utf-16-le")],  # was '"\x00a\x00n…" is not an answer', exit 1
    *[Case(f"CSV header {header}", (*CHECK, "--answers", File("d.csv", f"{header}\n" + (
        ";" if ";" in header else ",").join(["s1", "0.7", "0.8"]) + "\n")),
        (f"{{0}}:1: {piece}", "keep one")) for header, piece in DUPLICATE_COLUMNS],
    # a single check's flags with a class, and a vertex where the answer has none: never ignored
    *[Case(f"CSV with {' '.join(args)}", (*CHECK, *args, "--answers",
                                         File("c.csv", "id,answer\ns1,1.04\n")), (piece,))
      for args, piece in [(("--N-dot-L", "0.7"), "give the class's steps as columns"),
                          (("--vertex", "1"), "has no [triangle]"),
                          (("--light", "2"), "--light 2 with --answers")]],
    Case("CSV vertex column, no triangle", (*CHECK, "--answers", File(
        "v.csv", "id,vertex,answer\ns1,0,1.04\n")), ("{0}:2: vertex 0:", "has no [triangle]")),
    Case("answer key duplicate column", ("check", File("k-key.csv", "id,variant,file,file\nv01,1,"
                                                       "a.toml,b.toml\n"),
                                         "--answers", File("c.csv", "id,answer\nv01,1\n")),
         ('{0}:1: the column "file" appears',)),
    Case("UTF-16 answer key", ("check", File("k-key.csv", "id,variant,file\nv01,1,a.toml\n".encode(
        "utf-16-le")), "--answers", File("c.csv", "id,answer\nv01,1\n")),
        (f"{{0}}: not UTF-8 ({NUL})",)),
    # Integer options out of range: said at the option, before anything is written or served.
    *[Case(f"demo --serve --port {port[:8]}", ("demo", P_ABS, "--out", Tmp("d"), "--serve",
                                               "--port", port),
           (f"--port {int(port)}: give a port from 0 to 65535",), absent=(0,))
      for port in ["99999", "-1", "65536", "10" * 30]],  # was OverflowError from bind(), exit 1
    *[Case(f"demo --port {port[:8]}", ("demo", P_ABS, "--out", Tmp("d"), "--port", port),
           ("--port",), absent=(0,)) for port in ["99999", "-1", "65536", "10" * 30]],
    *[Case(short(args), tuple(args), (piece,), writes_nothing=True) for args, piece in [
        (["bench", "--repeats", "0"], "--repeats 0: give a number of repeats from 1 to"),
        (["bench", "--repeats", "10" * 20], "--repeats 1010"),
        (["bench", "--random", "-1"], "--random -1: give a number of points from 0 to"),
        (["bench", "--random", "100000000000"], "--random 100000000000"),
        (["bench", "--sizes", "256,,1024"], '--sizes "256,,1024"'),
        (["bench", "--sizes", "256,"], '--sizes "256,"'),
        (["render", "s03-sphere-darkest", "--size", "0"], "--size"),
        (["render", "s03-sphere-darkest", "--size", "9" * 30], "--size"),
        (["generate", P_ABS, "--count", "0"], "--count 0 must be 1 or more"),
        (["generate", P_ABS, "--count", "9" * 30], "--count"),
        (["check", P_ABS, "--answer", "1", "--light", "0"], "--light 0"),
        (["check", P_ABS, "--answer", "1", "--light", "-5"], "--light -5"),
        (["check", P_ABS, "--answer", "1", "--light", "9" * 30], "--light"),
        (["demo", P_ABS, "--out", "x", "--port", "1.5"], "--port"),
    ]],
    # solve and eval: a file, a format, an option, a flag (these rows were tests/test_cli.py's).
    *[Case(name, tuple(args), (piece,)) for name, args, piece in [
        ("solve nope.toml", ["solve", "nope.toml"], "nope.toml: no such file; check the path."),
        ("solve --format html", ["solve", POINT_P, "--format", "html"], "'html' is not one of"),
        ("solve --formt", ["solve", POINT_P, "--formt", "json"], "No such option: --formt"),
        ("solve --precision float8", ["solve", POINT_P, "--precision", "float8"],
         '--precision "float8" is not supported'),
        ("eval --light Il=2", [*P_FLAGS[:-2], "--light", "I_L=1,1,1 Il=2"], 'unknown key "Il"'),
        ("eval --N 0,0,0", [*P_FLAGS, "--N", "0,0,0"], "--N has zero length"),
        ("eval --n -1", [*P_FLAGS, "--n", "-1"], "--n is negative"),
        ("eval --k-d nan", [*P_FLAGS, "--k-d", "nan"], "--k-d is NaN; give a finite number"),
        ("eval --model lambert", [*P_FLAGS, "--model", "lambert"],
         '--model is the string "lambert"'),
    ]],
    # Every other command's own bad input (these rows were in the commands' test files).
    Case("compare nope.toml", ("compare", "problems/nope.toml"), ("problems/nope.toml: no such",)),
    Case("shader nope.toml", ("shader", "problems/nope.toml"), ("problems/nope.toml: no such",)),
    Case("shader --effect phong", ("shader", POINT_P, "--effect", "phong"), ("--effect",)),
    Case("demo --three .", ("demo", POINT_P, "--out", Tmp("p"), "--three", "."),
         ("has no build/three.module.js",), absent=(0,)),
    Case("shader --shading flat", ("shader", POINT_P, "--shading", "flat"), ("--shading",)),
    Case("shader --out --format json", ("shader", POINT_P, "--out", Tmp("s"), "-f", "json"),
         ("--out writes GLSL files",), absent=(0,)),
    Case("demo --offline --three", ("demo", POINT_P, "--out", Tmp("p"), "--offline", "--three",
                                    "."), ("--offline draws without three.js",), absent=(0,)),
    *[Case(f"render {short(args)}", ("render", *args), (piece,)) for args, piece in [
        ([POINT_P], "has no [sphere]"),
        ([SPHERE, "--size", "100000"], "--size 100000 is too large"),
        ([SPHERE, "--mesh", "missing.obj"], "missing.obj: no such file"),
        ([SPHERE, "--shading", "flat", "--size", "8"], "--shading shades a mesh"),
        ([SPHERE, "--mesh", "torus", "--tessellate", "4"], "choose one"),
        ([SPHERE, "--tessellate", "1"], "--tessellate"),
        ([SPHERE, "--size", "8", "--explain", "3"], '--explain "3": the pixel "3" is not ROW,COL'),
        ([SPHERE, "--size", "8", "--explain", "2,8"], "pixel (2, 8) is outside the 8×8"),
        ([SPHERE, "--size", "8", "--explain", "0,0"], "pixel (0, 0) shows the background"),
        ([SPHERE, "--size", "8", "--mesh", "torus", "--explain", "0,0"], "shows the background"),
    ]],
    Case("render a bad OBJ", ("render", SPHERE, "--mesh", File("bad.obj", "v 0 0 0\nf 1 2 3\n")),
         ("bad.obj:2: vertex index 2 is out of range",)),
    Case("solve --plot without a sweep", ("solve", POINT_P, "--plot", Tmp("x.png")),
         ("--plot needs exactly one sweep problem",), absent=(0,),
         quiet_stdout=False),  # the point is solved and printed before --plot is refused
    Case("explore an unknown name", ("explore", "nothing-like-it"),
         ("no such file; give a .toml file",)),
    Case("explore a bad file", ("explore", File("bad.toml", '[problem]\ntitle = "x"\n')),
         ("missing section [ambient]",)),
    Case("explore on a pipe", ("explore", "q08"), ("needs a terminal",)),
    Case("solve -p float8 names all", ("solve", P_ABS, "-p", "float8"), ("all",)),
    Case("bench --sizes big", ("bench", "--sizes", "big"), ("--sizes",)),
    Case("check --format html", (*CHECK, "--answer", "1", "--format", "html"), ("--format",)),
    *[Case(f"check {flag} on Phong", (*CHECK, flag, value), ("uses the Phong model",))
      for flag, value in [("--H-hat", "0,0,1"), ("--N-dot-H", "1")]],
    # Other commands' paths and counts.
    Case("list an empty folder", ("list", Tmp("x", "folder")),
         ("holds no .toml problem files",)),  # was an empty table and exit 0
    Case("list a file", ("list", File("x", "x")), ("is not a folder",)),  # was "no such folder"
    Case("render --out .jpg", ("render", SPHERE, "--out", Tmp("s03.jpg"), "--size", "8"),
         ("ending in .png",), absent=(0,)),  # was a PNG under a .jpg name
    Case("render on a pipe", ("render", "s04-sphere-brightest", "--size", "8"),
         line="render: no terminal to draw a preview on; give --out FILE.png.", elsewhere=True),
    Case("solve --plot .txt", ("solve", SWEEP, "--plot", Tmp("q9.txt")), ("ending in .png",),
         quiet_stdout=False),  # the sweep is solved and printed before --plot is refused
    *[Case(f"bench {' '.join(args)}", ("bench", *args), (message,)) for args, message in [
        (("--problems", "no-such-folder"), "no such folder"),  # was the built-in suite
        (("--plot", "trade-off.svg"), "ending in .png"),  # was a ValueError after the run
        (("--plot", "/no/such/folder/t.png"), "its folder does not exist"),
    ]],
    Case("generate --count 100000", ("generate", POINT_P, "--count", "100000", "--out", Tmp()),
         ("at most 1000",)),  # ran for minutes writing files
    Case("generate --out ''", ("generate", P_ABS, "--out", ""), ("names no folder", "--out week3"),
         writes_nothing=True),  # wrote every variant into the current folder, exit 0
    Case("shader --out ''", ("shader", P_ABS, "--out", ""), ("names no folder", "--out week3"),
         writes_nothing=True),  # wrote phong.vert and phong.frag into the current folder
    Case("demo --out ''", ("demo", P_ABS, "--out", "", "--offline"), ("names no folder",),
         writes_nothing=True),
    Case("generate a triangle", ("generate", TRIANGLE, "--out", Tmp()),
         ("[triangle] problems have no variants",),
         writes_nothing=True),  # wrote bare eye-space points, the triangle lost
    Case("generate a transform", ("generate", STRETCHED, "--out", Tmp()),
         ("[transform] problems have no variants",), writes_nothing=True),
    Case("a typo in a command", ("sovle", POINT_P),
         ("Did you mean 'solve'? see phongcalc --help.",)),  # was "…'solve'?; see …"
    # A bad file among good ones: exit 2, even after a differing [expected] answer (exit 1).
    Case("bad after a differing answer", ("solve", edit("I = [1, 1, 0]", "I = [1, 0.9, 0]",
                                                        name="wrong.toml"),
                                          File("broken.toml", "[problem]\n")),
         ("{1}",), quiet_stdout=False),
    # Eye space ([transform]) and a triangle ([triangle]): each bad value names its key and fix.
    *[Case(f"transform {name}", ("solve", Edit(E02, ((old, new),))), (f"{{0}}: {line}",))
      for name, old, new, line in [
        ("singular model", "[0, 0, 1, 3], [0, 0, 0, 1]]", "[0, 0, 0, 3], [0, 0, 0, 1]]",
         '[transform] "model" is singular (its upper 3×3 has determinant 0), so no normal '
         "matrix exists; give an invertible matrix."),
        ("not 4x4", "model = [[1, 0, 0, 1], ", "model = [",
         '[transform] "model" is a list of 3; give a 4×4 matrix'),
        ("projective", "[0, 0, 1, 3], [0, 0, 0, 1]]", "[0, 0, 1, 3], [0, 0, 1, 1]]",
         '[transform] "model"[3] is not [0, 0, 0, 1]; give an affine matrix'),
        ("irrational look_at", "eye = [11, 2, 3]", "eye = [11, 3, 3]",
         '[transform] "look_at" gives a camera whose axes have irrational lengths'),
        ("up along the view", "up = [0, 1, 0]", "up = [1, 0, 0]",
         '[transform] "look_at".up is parallel to target − eye; give an up direction'),
        ("view and look_at", "look_at =", 'view = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], '
         '[0, 0, 0, 1]]\nlook_at =',
         '[transform] needs exactly one of "view" and "look_at"; keep one.'),
        ("with an eye", "N = [2, 0, 2]", "N = [2, 0, 2]\neye = [0, 0, 1]",
         '[geometry] "eye" is not used with [transform]'),
        ("zero normal", "N = [2, 0, 2]", "N = [0, 0, 0]",
         '[geometry] "N" has zero length; give a nonzero surface normal.'),
        ("unknown key", "look_at =", "lookat =", '[transform] unknown key "lookat"'),
        # A determinant or an eye-space point that float64 cannot hold: a traceback before.
        ("tiny entries", "[[1, 0, 0, 1], [0, 1, 0, 2], [0, 0, 1, 3]",
         "[[1e-308, 0, 0, 1], [0, 1e-308, 0, 2], [0, 0, 1e-308, 3]",
         '[transform] "model"[0] is out of range; give entries of 0 or of size 1e-30 to 1e30'),
        ("huge entries", "[[1, 0, 0, 1]", "[[2e308, 0, 0, 1]",
         '[transform] "model"[0] is out of range; give entries of 0 or of size 1e-30 to 1e30'),
        ("eye space beyond float64", "P = [0, 0, 0]", "P = [1e308, 0, 0]",
         "[transform] puts P beyond float64's range in eye space"),
      ]],
    *[Case(f"triangle {name}", ("solve", Edit(T02, ((old, new),))), (f"{{0}}: {line}",))
      for name, old, new, line in [
        ("weights not summing to 1", "at = [0.25, 0.25, 0.5]", "at = [0.25, 0.25, 0.4]",
         '[triangle] "at" sums to 0.9, not 1; give barycentric weights that sum to 1 exactly.'),
        ("weights a hair over 1", "at = [0.25, 0.25, 0.5]", "at = [1e-300, 0.5, 0.5]",
         '[triangle] "at" sums to 1 + 1e-300, not 1; give'),  # "sums to 1, not 1" said nothing
        ("negative weight", "at = [0.25, 0.25, 0.5]", "at = [-0.25, 0.75, 0.5]",
         '[triangle] "at" has a negative weight'),
        ("degenerate", "[0, 4, 0]]", "[8, 0, 0]]",
         '[triangle] "positions" lie on one line (a degenerate triangle)'),
        ("zero normal", "[4, 1, 1]", "[0, 0, 0]",
         '[triangle] "normals"[1] has zero length; give a nonzero vertex normal.'),
        ("huge normal", "[4, 1, 1]", "[4e308, 1, 1]",
         '[triangle] "normals"[1] is out of range; give coordinates of 0 or of size 1e-30'),
        ("unknown shading", "at = [0.25, 0.25, 0.5]", 'at = [0.25, 0.25, 0.5]\nshading = "smooth"',
         '[triangle] "shading" is the string "smooth"; choose one of "all", "flat", "gouraud", '
         '"phong".'),
        ("two positions", "positions = [[0, 0, 0], ", "positions = [",
         '[triangle] "positions" is a list of 2; give three vertex positions'),
        ("normals in the face", "[4, -1, 1]]", "[-8, 0, -2]]",
         '[triangle] "normals" sum to a vector in the face\'s plane'),
        ("with N", "eye = [1, 1, 6]", "eye = [1, 1, 6]\nN = [0, 0, 1]",
         '[geometry] "N" is not used by a triangle'),
        ("eye at a vertex", "eye = [1, 1, 6]", "eye = [4, 0, 0]",
         '[geometry] "eye" is at vertex 1 of the triangle; put the eye off the face.'),
        ("with a transform", "[geometry]", "[transform]\nview = [[1, 0, 0, 0], [0, 1, 0, 0], "
         "[0, 0, 1, 0], [0, 0, 0, 1]]\n\n[geometry]",
         "[triangle] and [transform] together"),
        ("light at the point asked", "L = [10, 0, -1]", "position = [1, 2, 0]",  # Σ wᵢpᵢ
         '[[lights]][0] "position" is at the triangle\'s point asked (Σ wᵢpᵢ at the weights '
         '[triangle] "at"); move the light off the surface point.'),
      ]],
    # A point the file does not give as P is named as the file gives it.
    *[Case(f"light at {name}", ("solve", Edit(source, edits)), (f"{{0}}: {line}",))
      for name, source, edits, line in [
        ("a sweep's first point", SWEEP, (("position = [-2, 2, 0]", "position = [-4, 0, 0]"),),
         '[[lights]][0] "position" is at the sweep\'s first point ([sweep] "from"); move the '
         "light off the surface point."),
        ("a sphere's front point", SPHERE, (("L = [-1, 1, 1]", "position = [0, 0, 1]"),),
         '[[lights]][0] "position" is at the sphere\'s point nearest the eye'),
        ("P in world space", E02, (("L = [0, 0, 10]", "position = [1, 2, 3]"),),  # M_model·0
         '[[lights]][0] "position" is at [geometry] "P" (in world space: M_model·P); move the '
         "light off the surface point."),
        ("a file's P", POINT_P, (("V = [0, 0, 10]", "P = [1, 1, 1]\nV = [0, 0, 10]"),
                        ("L = [-10, 0, 0]", "position = [1, 1, 1]")),
         '[[lights]][0] "position" is at [geometry] "P"; move the light off the surface point.'),
      ]],
    Case("eye at a sweep's first point", ("solve", Edit(SWEEP, (("eye = [2, 2, 0]",
                                                                 "eye = [-4, 0, 0]"),))),
         ('{0}: [geometry] "eye" is at the sweep\'s first point ([sweep] "from"); put the eye '
          "off the surface point.",)),
]


@pytest.mark.parametrize("case", TABLE, ids=lambda c: c.id)
def test_bad_input_is_one_located_line(tmp_path, monkeypatch, case):
    if case.elsewhere or case.writes_nothing:
        monkeypatch.chdir(tmp_path)
    made = []
    argv = []
    for a in case.argv:
        if isinstance(a, Edit | File | Tmp):
            made.append(a.make(tmp_path))
            argv.append(made[-1])
        else:
            argv.append(a)

    def fill(text):
        for k, path in enumerate(made):
            text = text.replace(f"{{{k}}}", str(path))
        return text

    result = run(*argv, stdin=case.stdin)
    line = refused(result, *map(fill, case.pieces), line=case.line and fill(case.line),
                   quiet_stdout=case.quiet_stdout, warnings=case.warnings)
    places = [*made, *(a for a in argv if isinstance(a, str | Path))]
    assert located(line, places) == (not case.unlocated), (line, case.unlocated)
    for word in case.not_in:
        assert word not in line
    for k in case.absent:
        assert not made[k].exists(), made[k]
    if case.writes_nothing:
        assert set(tmp_path.iterdir()) <= set(made)


def test_the_table_has_an_id_per_case():
    assert len({c.id for c in TABLE}) == len(TABLE)
