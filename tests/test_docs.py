"""The repository stands on its own: no path outside it, and docs/lecture.md stays true.

The lecture page names each of the lecture's ten questions and the bundled problem that solves
it, and every command in its ``sh`` blocks runs (through typer's runner, as tests/test_readme.py
runs the README's) with the exit status the page gives (0 unless the line ends in ``# exit N``).
"""

import re
import shlex
import tomllib
from pathlib import Path

import pytest
from typer.testing import CliRunner

from phongcalc.cli import app

ROOT = Path(__file__).resolve().parents[1]
LECTURE = ROOT / "docs" / "lecture.md"
# The lecture's questions, in its order, by what each asks (docs/lecture.md's headings).
QUESTIONS = {1: "the model", 2: "white light", 3: "darkest pixel", 4: "brightest pixel",
             5: "blue light", 6: "red light", 7: "specular highlight", 8: "point P",
             9: "grey world", 10: "shaders"}
SHIPPED = ["README.md", "pyproject.toml", "MANIFEST.in", "docs", "tests", "problems", "src",
           "demo/page.html", "demo/check.html", ".ci"]


def shipped_files():
    for name in SHIPPED:
        path = ROOT / name
        if path.is_file():
            yield path
        elif path.is_dir():
            for file in sorted(path.rglob("*")):
                skip = any(part == "__pycache__" or part.endswith(".egg-info")
                           for part in file.parts)
                if file.is_file() and not skip and file.suffix != ".png":
                    yield file


def test_nothing_in_the_repository_names_a_path_outside_it():
    outside = re.compile(r"\.\./shared")
    found = [f"{path.relative_to(ROOT)}:{number}"
             for path in shipped_files()
             for number, line in enumerate(path.read_text(encoding="utf-8", errors="replace")
                                           .splitlines(), 1)
             if outside.search(line) and path != Path(__file__).resolve()]
    assert found == []


def test_the_readme_starts_at_the_lecture_page_and_names_only_pages_that_exist():
    """The README is also the package's description on an index page, where a relative link
    is dead: it names its pages as paths (in a checkout and in the sdist), each one real."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    first = text.split("\n\n")[1]
    assert "docs/lecture.md" in first
    assert re.findall(r"\]\((?!https?:)([^)]+)\)", text) == []  # no relative link
    named = set(re.findall(r"\bdocs/[\w./-]*\w", text))
    assert len(named) >= 15
    for target in named:
        assert (ROOT / target).exists(), target
    manifest = (ROOT / "MANIFEST.in").read_text(encoding="utf-8")
    assert re.search(r"^graft docs$", manifest, re.M)  # the sdist carries every page named


def test_the_readme_installs_only_what_exists():
    """No package index has phongcalc: the README builds a wheel and installs that file, and
    the file it names is the one `python -m build` writes for this version."""
    from phongcalc import __version__

    text = " ".join((ROOT / "README.md").read_text(encoding="utf-8").split())
    assert "pipx install phongcalc" not in text
    assert not re.search(r"pip install phongcalc\b(?!` finds nothing)", text)
    assert "python -m build" in text
    assert f"pip install dist/phongcalc-{__version__}-py3-none-any.whl" in text


def sections():
    """docs/lecture.md's question sections: {number: (heading, body)}."""
    text = LECTURE.read_text(encoding="utf-8")
    parts = re.split(r"^## Question (\d+): (.*)$", text, flags=re.M)
    return {int(number): (heading, body)
            for number, heading, body in zip(parts[1::3], parts[2::3], parts[3::3], strict=True)}


def test_the_lecture_page_names_every_question_in_order():
    found = sections()
    assert list(found) == list(QUESTIONS)
    for number, what in QUESTIONS.items():
        assert what.lower() in found[number][0].lower(), (number, found[number][0])


def test_each_question_names_the_bundled_problems_that_solve_it():
    found = sections()
    bundled = {path.stem: tomllib.loads(path.read_text(encoding="utf-8"))["problem"]["source"]
               for path in (ROOT / "problems").glob("*.toml")}
    for name, source in bundled.items():
        question = re.match(r"lecture, question (\d+)", source)
        if question:
            assert f"phongcalc solve {name}" in found[int(question[1])][1], (name, source)
    for number, (_, body) in found.items():
        names = re.findall(r"^phongcalc (?:solve|shader|eval) (\S+)", body, re.M)
        assert names, f"question {number} has no command that solves it"
        assert all(name in bundled or name.startswith("--") for name in names), names


def commands(text=None):
    text = LECTURE.read_text(encoding="utf-8") if text is None else text
    for block in re.findall(r"^```sh\n(.*?)^```", text, re.S | re.M):
        for line in block.splitlines():
            line, _, comment = line.partition("   # ")
            if line.strip():
                exit_code = re.fullmatch(r"exit (\d+).*", comment.strip())
                yield line.strip(), int(exit_code[1]) if exit_code else 0


def test_the_lecture_page_shows_commands():
    assert len(list(commands())) >= 20


@pytest.mark.parametrize(("command", "exit_code"), list(commands()), ids=lambda c: str(c)[:60])
def test_each_command_on_the_lecture_page_runs(command, exit_code, tmp_path, monkeypatch):
    words = shlex.split(command)
    assert words[0] == "phongcalc"
    monkeypatch.chdir(tmp_path)  # commands that write files write them here
    result = CliRunner().invoke(app, words[1:], env={"COLUMNS": "100"})
    assert result.exit_code == exit_code, result.output
    assert "Traceback" not in result.output


def run(command):
    result = CliRunner().invoke(app, shlex.split(command)[1:], env={"COLUMNS": "100"})
    return " ".join(result.output.split())


def test_the_values_the_lecture_page_quotes_are_what_its_commands_print(tmp_path, monkeypatch):
    """Each value quoted in a question's text as code (`I = [1, 1, 0]`, `≈ [4.041e-12, 0, 0]`)
    is printed, word for word, by that question's commands (line breaks aside)."""
    monkeypatch.chdir(tmp_path)
    quoted = 0
    for number, (_, body) in sections().items():
        prose = re.sub(r"^```.*?^```", "", body, flags=re.S | re.M)
        values = [span for span in re.findall(r"`([^`]+)`", prose)
                  if re.match(r"(I |I_unclamped|≈|\[|R̂|N̂)", span) and re.search(r"\d", span)]
        printed = " ".join(run(command) for command, _ in commands(body)
                           if "-o " not in command and "--out " not in command)
        for value in values:
            assert " ".join(value.split()) in printed, (number, value)
        quoted += len(values)
    assert quoted >= 15


@pytest.mark.parametrize("fmt", ["text", "markdown"])
def test_list_of_the_lectures_problems_names_the_lecture_page(fmt, tmp_path):
    """`list` of the lecture's problems points at docs/lecture.md (as a page of the docs); a
    folder of one's own problems does not."""
    page = "docs/lecture.md in phongcalc's documentation"
    lecture = CliRunner().invoke(app, ["list", "problems", "-f", fmt], env={"COLUMNS": "100"})
    assert lecture.exit_code == 0 and page in " ".join(lecture.output.split())
    own = tmp_path / "own.toml"
    text = (ROOT / "problems" / "q08-point-p.toml").read_text(encoding="utf-8")
    own.write_text(re.sub(r'(?m)^source = .*\n', "", text), encoding="utf-8")
    mine = CliRunner().invoke(app, ["list", str(tmp_path), "-f", fmt], env={"COLUMNS": "100"})
    assert mine.exit_code == 0 and "own.toml" in mine.output
    assert "docs/lecture.md" not in mine.output


def test_the_library_page_runs_as_written_from_any_folder(tmp_path, monkeypatch):
    """docs/library.md's examples are doctests, run from a folder with no problems/ in it: the
    bundled names are what makes them work there."""
    import doctest

    monkeypatch.chdir(tmp_path)
    page = (ROOT / "docs" / "library.md").read_text(encoding="utf-8")
    blocks = re.findall(r"^```pycon\n(.*?)^```", page, re.S | re.M)
    test = doctest.DocTestParser().get_doctest("\n".join(blocks), {}, "library.md",
                                               "docs/library.md", 0)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    runner.run(test)
    assert len(test.examples) >= 20
    assert runner.failures == 0


# Words a student meets: a problem's text names no issue, test or piece of the code.
DEVELOPER_WORDS = re.compile(r"\bissues?\b|\btests?/|\btest_\w+|\w\.py\b|\bTODO\b|\bFIXME\b|"
                             r"\breview\w*\b|\bcommit\b|#\d+|\bpytest\b|\bdoctest", re.I)


def student_texts(data, where=""):
    """Every string of a problem file, by its place (the title, source, reading, notes, ...)."""
    if isinstance(data, str):
        yield where, data
    elif isinstance(data, dict):
        for key, value in data.items():
            yield from student_texts(value, f"{where}.{key}".lstrip("."))
    elif isinstance(data, list):
        for k, value in enumerate(data):
            yield from student_texts(value, f"{where}[{k}]")


@pytest.mark.parametrize("path", sorted((ROOT / "problems").glob("*.toml")), ids=lambda p: p.name)
def test_no_problem_speaks_to_developers(path):
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    found = [(where, m[0]) for where, text in student_texts(data)
             for m in DEVELOPER_WORDS.finditer(text)]
    assert found == []


def test_developer_words_are_found_where_they_were():
    """The check above finds what the homework problem used to say."""
    old = ('source = "phongcalc homework checks (issue 7)"\n'
           'reading = "exact; tests/test_check.py checks it again"')
    found = [m[0] for _, text in student_texts(tomllib.loads(old))
             for m in DEVELOPER_WORDS.finditer(text)]
    assert found == ["issue", "tests/", "test_check"]


def test_list_and_a_handout_speak_to_students():
    """What `list` and a handout show of the problems' texts: none of those words."""
    shown = [CliRunner().invoke(app, ["list", "problems"], env={"COLUMNS": "200"}),
             CliRunner().invoke(app, ["solve", "hw-two-lights", "-f", "markdown"])]
    for result in shown:
        assert result.exit_code == 0, result.output
        assert "Made for checking homework" in result.output or "hw-two-lights" in result.output
        assert DEVELOPER_WORDS.findall(result.output) == []


def test_the_library_reads_standard_input_for_dash_as_the_command_does(monkeypatch, tmp_path):
    """The one row of docs/library.md's table its doctests cannot show: "-" is standard input,
    and its errors name "<stdin>", as `phongcalc solve -` does."""
    import io

    import phongcalc

    monkeypatch.chdir(tmp_path)
    text = (ROOT / "problems" / "q08-point-p.toml").read_bytes()
    monkeypatch.setattr("sys.stdin", io.TextIOWrapper(io.BytesIO(text), encoding="utf-8"))
    assert phongcalc.solve("-").value("I_unclamped").exact == "[3√2/10 + 31/50, 3√2/10 + 31/50, 0]"
    monkeypatch.setattr("sys.stdin", io.TextIOWrapper(io.BytesIO(b"[problem]\n"), encoding="utf-8"))
    with pytest.raises(phongcalc.ProblemError, match=r"^<stdin>: "):
        phongcalc.solve("-")
