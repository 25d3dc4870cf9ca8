"""The studio's JSON API through Starlette's test client: every endpoint with good and bad input, and the
same programs as ``tabula synthesize --format json`` for the four examples."""

from __future__ import annotations

import base64
import json
import threading

import pytest
from starlette.testclient import TestClient

from conftest import EXAMPLES, REFERENCE_CASES, REPO
from tabula.studio import ENDPOINTS, create_app
from tabula.studio.web import BODY_LIMIT, MAP_BODY_LIMIT
from tabula.workbench import SessionPool, Store, read_case, sync_recordings
from tabula.workbench.store import MAX_MAPS, example_data

EXAMPLE_NAMES = [p.stem for p in EXAMPLES]
TINY_YAML = "image: tiny.pgm\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
TINY_PGM = b"P5\n8 6\n255\n" + bytes([254] * 48)  # 4 m x 3 m, all free


@pytest.fixture
def client():
    with TestClient(create_app()) as c:
        yield c


def example(name: str) -> dict:
    return example_data(name)


def tiny_case(**changes) -> dict:
    """Two regions on a blank grid and one recording from the first to the second."""
    case = {"format": "tabula-case/1", "name": "tiny", "domain": "home",
            "world": {"regions": [{"name": "home base", "polygon": [[0, 0], [1, 0], [1, 1], [0, 1]]},
                                  {"name": "kitchen", "polygon": [[2, 0], [3, 0], [3, 1], [2, 1]]}]},
            "recordings": [{"utterance": "Say hello.", "sketch": {"polyline": [[0.5, 0.5], [2.5, 0.5]]}}]}
    case.update(changes)
    return case


def error_of(response, status: int) -> str:
    assert response.status_code == status, response.text
    body = response.json()
    assert set(body) >= {"error", "kind"}
    return body["error"]


# ---------------------------------------------------------------- reference data


def test_api_index_lists_every_endpoint(client):
    listed = client.get("/api").json()["endpoints"]
    assert [(e["method"], e["path"]) for e in listed] == [(m, p) for m, p, _ in ENDPOINTS]
    for method, path, _ in ENDPOINTS:  # every GET without a parameter answers
        if method == "GET" and "{" not in path and "?" not in path:
            assert client.get(path).status_code == 200, path


def test_page_and_static_files_are_served_with_a_strict_policy(client):
    page = client.get("/")
    assert page.status_code == 200 and "<svg id=\"canvas\"" in page.text
    policy = page.headers["content-security-policy"]
    assert "default-src 'self'" in policy and "script-src 'self'" in policy
    for path in ("/static/studio.css", "/static/js/main.js", "/static/js/canvas.js"):
        assert client.get(path).status_code == 200, path
    assert client.get("/static/../../pyproject.toml").status_code == 404


def test_page_fetches_nothing_from_elsewhere(client):
    sources = [client.get("/").text] + [client.get(f"/static/js/{n}.js").text
                                        for n in ("main", "api", "model", "canvas", "panels", "files")]
    for text in sources:
        assert "http://" not in text.replace('http://www.w3.org/2000/svg', '') and "https://" not in text


def test_domains_are_listed_and_shown(client):
    names = [d["name"] for d in client.get("/api/domains").json()["domains"]]
    assert names == ["home", "hospital", "office", "store"]
    home = client.get("/api/domains/home").json()
    assert home["name"] == "home" and any(a["name"] == "grab" for a in home["actions"])


@pytest.mark.parametrize("name", ["moon", "home.json", "passwd.json"])
def test_an_unknown_domain_is_refused_without_reading_a_file(client, name):
    assert error_of(client.get(f"/api/domains/{name}"), 422).startswith("domain: unknown domain; known: home, ")


def test_a_domain_path_matches_no_route(client):
    assert client.get("/api/domains/../../etc/passwd.json").status_code == 404
    assert client.get("/api/domains/%2Fetc%2Fpasswd.json").status_code == 404


def test_a_domain_file_can_be_uploaded_and_used(client):
    upload = {"name": "mine", "extends": "home", "catalog": [{"name": "attic", "categories": ["location", "room"]},
                                                            {"name": "box", "categories": ["grabbable"]}]}
    answer = client.post("/api/domains?name=mine.json", json=upload)
    assert answer.status_code == 200 and answer.json()["domain"]["name"] == "mine"
    assert "mine.json" in [d["name"] for d in client.get("/api/domains").json()["domains"]]
    case = tiny_case(domain="mine.json",
                     recordings=[{"utterance": "", "sketch": ["home base", "attic"]}])
    program = client.post("/api/synthesize", json=case).json()["program"]
    assert program["domain"] == "mine" and [s["location"] for s in program["states"]] == ["home base", "attic"]


@pytest.mark.parametrize("name, body, field", [
    ("../evil.json", {"name": "x", "extends": "home"}, "domain.name"),
    ("x.txt", {"name": "x", "extends": "home"}, "domain.name"),
    ("x.json", {"name": "x", "extends": "/etc/other.json"}, "domain.extends"),
    ("x.json", {"name": "x", "state": "nope", "actions": []}, "domain.state"),
])
def test_bad_domain_uploads_name_the_field(client, name, body, field):
    assert error_of(client.post(f"/api/domains?name={name}", json=body), 422).startswith(f"{field}: ")


def test_bundled_maps_are_listed_and_drawn(client):
    maps = client.get("/api/maps").json()["maps"]
    assert [m["image"] for m in maps] == ["maps/map_small.pgm", "maps/store.pgm"]
    png = client.get("/api/maps/image", params={"image": "maps/store.pgm"})
    assert png.headers["content-type"] == "image/png" and png.content[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("image", ["../examples/maps/store.pgm", "/etc/passwd", "store.pgm", ""])
def test_a_map_is_found_by_name_only(client, image):
    assert "unknown map" in error_of(client.get("/api/maps/image", params={"image": image}), 422)


def test_a_ros_map_can_be_uploaded_and_used(client):
    body = {"name": "tiny.pgm", "yaml": TINY_YAML, "pgm": base64.b64encode(TINY_PGM).decode()}
    info = client.post("/api/maps", json=body).json()
    assert info == {"image": "tiny.pgm", "width": 8, "height": 6, "resolution": 0.5, "origin": [0.0, 0.0, 0.0],
                    "bundled": False, "bounds": [0.0, 0.0, 4.0, 3.0]}
    case = tiny_case(map={"image": "tiny.pgm", "resolution": 0.5, "origin": [0, 0, 0]})
    assert client.post("/api/synthesize", json=case).json()["program"]["states"][1]["location"] == "kitchen"
    off = tiny_case(map={"image": "tiny.pgm", "resolution": 0.5, "origin": [0, 0, 0]},
                    recordings=[{"utterance": "", "sketch": {"polyline": [[0.5, 0.5], [9, 0.5]]}}])
    assert error_of(client.post("/api/synthesize", json=off), 422).startswith("recordings[0].sketch.polyline[1]: ")


@pytest.mark.parametrize("change, field", [
    ({"pgm": "not base64!"}, "map.pgm"),
    ({"pgm": base64.b64encode(b"P5\n8 6\n255\n" + bytes(10)).decode()}, "map.yaml.image"),
    ({"pgm": base64.b64encode(b"GIF89a").decode()}, "map.yaml.image"),
    ({"yaml": "resolution: -1\n"}, "map.yaml.resolution"),
    ({"yaml": "resolution: 0.5\norigin: [0, 0, 1.5]\n"}, "map.yaml.origin"),
    ({"name": "../x.pgm"}, "map.name"),
    ({"extra": 1}, "map.extra"),
])
def test_bad_map_uploads_name_the_field(client, change, field):
    body = {"name": "tiny.pgm", "yaml": TINY_YAML, "pgm": base64.b64encode(TINY_PGM).decode(), **change}
    assert error_of(client.post("/api/maps", json=body), 422).startswith(f"{field}: ")


def test_an_oversized_map_upload_is_refused_before_it_is_read(client):
    response = client.post("/api/maps", content=b"x" * (MAP_BODY_LIMIT + 1), headers={"content-type": "application/json"})
    assert "request body too large; the limit is 24 MiB" in error_of(response, 413)


def test_uploaded_maps_are_bounded():
    store = Store()
    for i in range(MAX_MAPS + 2):
        store.add_map(f"m{i}.pgm", TINY_YAML, TINY_PGM)
    uploaded = [m.image for m in store.maps() if not m.bundled]
    assert uploaded == [f"m{i}.pgm" for i in range(2, MAX_MAPS + 2)]


def test_examples_are_listed_and_served(client):
    listed = client.get("/api/examples").json()["examples"]
    assert [e["name"] for e in listed] == EXAMPLE_NAMES and all(e["description"] for e in listed)
    for name in EXAMPLE_NAMES:
        assert client.get(f"/api/examples/{name}").json() == json.loads((EXAMPLES[0].parent / f"{name}.json").read_text())
    assert "unknown example" in error_of(client.get("/api/examples/moon"), 422)


def test_the_initial_case_is_what_serve_was_given():
    with TestClient(create_app()) as plain:
        assert plain.get("/api/initial").json() == {"case": None}
    with TestClient(create_app(initial=example("tidy"))) as c:
        assert c.get("/api/initial").json()["case"]["name"] == "tidy"


# ---------------------------------------------------------------- parse


def test_parse_gives_the_hints_of_tabula_parse(client, run_cli):
    utterance = "When I arrive, bring in the groceries."
    case = {**example("groceries"), "recordings": []}
    hints = client.post("/api/parse", json={"utterance": utterance, "case": case}).json()["hints"]
    assert hints["clauses"][0]["trigger"] == {"action": "when_approach", "args": {}}
    assert hints["clauses"][1]["commands"][0]["alternatives"][0] == {"action": "put",
                                                                     "args": {"item": "groceries", "place": None}}
    cli = run_cli("parse", utterance, "--format", "json", "--domain", "home")
    only_domain = client.post("/api/parse", json={"utterance": utterance, "domain": "home"}).json()["hints"]
    assert only_domain == json.loads("\n".join(cli.out))


def test_parse_reads_the_previous_recording_for_pronouns(client, run_cli):
    body = {"utterance": "Put them in the cabinets.", "domain": "home", "previous": "Grab the groceries."}
    hints = client.post("/api/parse", json=body).json()["hints"]
    assert hints["clauses"][0]["commands"][0]["alternatives"][0]["args"] == {"item": "groceries", "place": "cabinets"}
    cli = run_cli("parse", body["utterance"], "--format", "json", "--domain", "home", "--after", body["previous"])
    assert hints == json.loads("\n".join(cli.out))
    alone = client.post("/api/parse", json={**body, "previous": ""}).json()["hints"]
    assert alone["clauses"][0]["commands"][0]["alternatives"][0]["args"]["item"] is None


@pytest.mark.parametrize("body, status, start", [
    ({}, 422, "utterance: missing"),
    ({"utterance": 3}, 422, "utterance: missing or not a string"),
    ({"utterance": "x" * 2001}, 422, "utterance: too long"),
    ({"utterance": "hi", "previous": 3}, 422, "previous: missing or not a string"),
    ({"utterance": "hi", "previous": "x" * 2001}, 422, "previous: too long"),
    ({"utterance": "hi", "domain": "moon"}, 422, "domain: unknown domain"),
    ({"utterance": "hi", "colour": "red"}, 422, "colour: unknown field"),
    ({"utterance": "hi", "case": {"format": "tabula-case/1", "domain": "home", "world": {"regions": [{"name": ""}]}}},
     422, "world.regions[0].name: "),
    ([], 422, "body: must be a JSON object"),
])
def test_bad_parse_requests(client, body, status, start):
    assert error_of(client.post("/api/parse", json=body), status).startswith(start)


# ---------------------------------------------------------------- synthesize


@pytest.mark.parametrize("name", EXAMPLE_NAMES)
def test_synthesize_gives_the_cli_program(client, run_cli, name):
    cli = run_cli("synthesize", EXAMPLES[EXAMPLE_NAMES.index(name)], "--format", "json")
    answer = client.post("/api/synthesize", json=example(name)).json()
    assert answer["program"] == json.loads("\n".join(cli.out))
    assert [w["message"] for w in answer["warnings"]] == [e.removeprefix("tabula synthesize: warning: ") for e in cli.err]
    text = run_cli("synthesize", EXAMPLES[EXAMPLE_NAMES.index(name)], "--no-feedback").out
    assert answer["text"].splitlines() == text
    steps = [f"  {s['number']}. {s['text']}" for part in answer["steps"] for s in part["steps"]]
    assert steps == [line for line in text if line[:4].strip().rstrip(".").isdigit()]


def test_synthesize_lists_the_constraints_the_program_keeps(client, run_cli):
    path = REPO / "tests" / "cases" / "order_garage_kitchen.json"
    answer = client.post("/api/synthesize", json=json.loads(path.read_text())).json()
    assert answer["keeps"] == [line for line in run_cli("synthesize", path).out if line.startswith("keeps: ")] != []
    assert client.post("/api/synthesize", json=example("groceries")).json()["keeps"] == []


def test_synthesize_reads_the_original_suites_format(client, run_cli):
    path = next(p for p in REFERENCE_CASES if p.stem.startswith("T1_"))
    answer = client.post("/api/synthesize", json=json.loads(path.read_text()))
    assert answer.json()["program"] == json.loads("\n".join(run_cli("synthesize", path, "--format", "json").out))


def test_synthesize_options_reach_the_backend(client, run_cli):
    for backend in ("cpsat", "z3"):
        answer = client.post("/api/synthesize", json=example("groceries"),
                             params={"backend": backend, "time_limit": 30, "feedback": 0}).json()
        assert answer["program"] == json.loads("\n".join(run_cli("synthesize", EXAMPLES[0], "--format", "json").out))
        assert answer["warnings"] == []


@pytest.mark.parametrize("params, start", [
    ({"backend": "magic"}, "backend: unknown backend; known: astar, cpsat, z3"),
    ({"time_limit": "soon"}, "time_limit: must be a number"),
    ({"time_limit": 0}, "time_limit: must be more than 0"),
    ({"time_limit": 1e6}, "time_limit: must be more than 0 and at most 120"),
    ({"session": "../../x"}, "session: a session token"),
    ({"feedback": "yes"}, "feedback: must be 0 or 1"),
])
def test_bad_options_name_the_parameter(client, params, start):
    assert error_of(client.post("/api/synthesize", json=tiny_case(), params=params), 422).startswith(start)


def test_bad_cases_give_the_clis_one_line_message(client, run_cli, write_case):
    bad = tiny_case(recordings=[{"utterance": "", "sketch": ["home base", "attic"]}])
    message = error_of(client.post("/api/synthesize", json=bad), 422)
    assert message == ("recordings[0].sketch[1]: unknown region: neither in the world nor in the entity catalog "
                       "(got 'attic')")
    assert run_cli("validate", write_case(bad)).err == [f"tabula validate: error: {message}"]


@pytest.mark.parametrize("change, start", [
    ({"domain": "../../etc/passwd.json"}, "domain: unknown domain"),
    ({"domain": "/etc/passwd.json"}, "domain: unknown domain"),
    ({"map": {"image": "/etc/passwd", "resolution": 0.05}}, "map.image: unknown map"),
    ({"map": {"image": "../examples/maps/store.pgm", "resolution": 0.05}}, "map.image: unknown map"),
    ({"format": "tabula-case/9"}, "format: unknown case format"),
    ({"recordings": []}, "recordings: a case needs at least one recording"),
    ({"world": {"regions": [{"name": "a", "polygon": [[0, 0], [2, 0], [2, 2], [0, 2]]},
                            {"name": "b", "polygon": [[1, 1], [3, 1], [3, 3], [1, 3]]}]},
      "recordings": [{"sketch": ["a", "b"]}]}, "world.regions[1].polygon: "),
])
def test_cases_naming_paths_or_breaking_rules_are_refused(client, change, start):
    assert error_of(client.post("/api/synthesize", json=tiny_case(**change)), 422).startswith(start)


def test_malformed_and_oversized_bodies(client):
    headers = {"content-type": "application/json"}
    assert "not JSON" in error_of(client.post("/api/synthesize", content=b"{bad", headers=headers), 400)
    twice = b'{"format": "tabula-case/1", "domain": "home", "domain": "home"}'
    assert error_of(client.post("/api/synthesize", content=twice, headers=headers), 422) == \
        "(top level): key given more than once (got 'domain')"
    assert "not UTF-8" in error_of(client.post("/api/synthesize", content=b'"\xff"', headers=headers), 400)
    assert "Content-Type: application/json" in error_of(
        client.post("/api/synthesize", content=b"{}", headers={"content-type": "text/plain"}), 415)
    big = json.dumps(tiny_case(description="x" * BODY_LIMIT)).encode()
    assert "the limit is 2 MiB" in error_of(client.post("/api/synthesize", content=big, headers=headers), 413)


def test_an_infeasible_recording_is_an_answer_not_an_error(client, run_cli, write_case):
    case = {"format": "tabula-case/1", "domain": "home", "world": {"regions": ["home base", "garage", "kitchen"]},
            "recordings": [{"utterance": "tell the story of Cinderella", "sketch": ["home base", "garage", "kitchen"]}]}
    answer = client.post("/api/synthesize", json=case)
    assert answer.status_code == 200
    body = answer.json()
    assert body["program"] is None and body["steps"] == [] and body["text"] is None
    cli = run_cli("synthesize", write_case(case))
    assert cli.code == 1 and cli.err[-1] == f"tabula synthesize: {body['failed']['message']}"
    assert [w["kind"] for w in body["warnings"]] == ["conflict"]
    assert body["recordings"][0]["status"] == "infeasible"
    assert "no admissible trace" in error_of(client.post("/api/verify", json={"case": case}), 422)


def test_a_page_session_is_edited_not_rebuilt():
    store = Store()
    pool = SessionPool(store)
    case = read_case(example("spill"), store)
    first = pool.run("page", case, "astar", 10.0, lambda s: s.outcomes)
    shorter = case.model_copy(update={"recordings": case.recordings[:2]})
    second = pool.run("page", shorter, "astar", 10.0, lambda s: s.outcomes)
    assert len(pool) == 1 and len(second) == 2
    assert second[0] is first[0] and second[1] is first[1]  # kept, not synthesized again
    reordered = case.model_copy(update={"recordings": (case.recordings[0], case.recordings[2], case.recordings[1])})
    third = pool.run("page", reordered, "astar", 10.0, lambda s: s.outcomes)
    assert third[0] is first[0] and third[1] is not first[1]
    other_backend = pool.run("page", case, "cpsat", 10.0, lambda s: (s.outcomes, s.time_limit))
    assert other_backend[0][0] is not first[0] and other_backend[1] == 10.0


def test_sync_recordings_keeps_the_common_prefix():
    store = Store()
    case = read_case(example("spill"), store)
    from tabula.workbench import session_for

    session = session_for(case, store)
    assert sync_recordings(session, case.recordings) == 0
    edited = (case.recordings[0], case.recordings[1].model_copy(update={"utterance": "When someone approaches, say hi."}))
    assert sync_recordings(session, edited) == 1
    assert [r.utterance for r in session.recordings] == [r.utterance for r in edited]


def test_a_long_solve_does_not_block_the_page(monkeypatch):
    from tabula.workbench import answers

    started, release = threading.Event(), threading.Event()
    real = answers.synthesis_answer

    def slow(session, feedback_time):
        started.set()
        release.wait(30)
        return real(session, feedback_time)

    monkeypatch.setattr(answers, "synthesis_answer", slow)
    with TestClient(create_app()) as c:
        results = {}
        worker = threading.Thread(target=lambda: results.setdefault("r", c.post("/api/synthesize", json=tiny_case())))
        worker.start()
        assert started.wait(30)
        assert c.get("/api/maps").status_code == 200  # served while the solve holds its worker
        assert c.post("/api/parse", json={"utterance": "say hello"}).status_code == 200
        release.set()
        worker.join(30)
    assert results["r"].status_code == 200


# ---------------------------------------------------------------- verify, simulate


def test_verify_gives_tabula_verifys_report(client, run_cli):
    props = ["always (put -> carrying)", "eventually at(kitchen)"]
    report = client.post("/api/verify", json={"case": example("groceries"), "properties": props}).json()
    cli = run_cli("verify", EXAMPLES[0], "--format", "json", *[a for p in props for a in ("--property", p)])
    expected = json.loads("\n".join(cli.out))
    assert {k: v for k, v in report.items() if k not in ("text", "input")} == \
        {k: v for k, v in expected.items() if k != "input"}
    assert [p["holds"] for p in report["properties"]] == [True, False]
    assert report["properties"][1]["counterexample"]["events"] == ["-"]
    assert "verdict: FAILS (1 of 2 properties hold)" in report["text"]


def test_verify_reads_a_program_file_too(client, run_cli):
    program = json.loads("\n".join(run_cli("synthesize", EXAMPLES[0], "--format", "json").out))
    report = client.post("/api/verify", json={"program": program, "properties": ["always !at(attic)"]})
    assert error_of(report, 422).startswith("property: 'always !at(attic)'")
    ok = client.post("/api/verify", json={"program": program, "properties": ["always (put -> carrying)"]}).json()
    assert ok["ok"] is True and ok["input"] == "program"


@pytest.mark.parametrize("body, start", [
    ({"case": "CASE", "properties": ["always (grab ->"]}, "property: 'always (grab ->': position 16"),
    ({"case": "CASE", "properties": "always put"}, "properties: must be a list"),
    ({"case": "CASE", "program": {}}, "body: give either a case or a program"),
    ({"properties": []}, "body: give either a case or a program"),
    ({"program": {"format": "tabula-program/1"}}, ""),
])
def test_bad_verify_requests(client, body, start):
    body = {k: example("groceries") if v == "CASE" else v for k, v in body.items()}
    assert error_of(client.post("/api/verify", json=body), 422).startswith(start)


def test_simulate_runs_an_event_script(client, run_cli):
    run = client.post("/api/simulate", json={"case": example("groceries"), "events": ["approach"], "steps": 6}).json()
    cli = json.loads("\n".join(run_cli("simulate", EXAMPLES[0], "--events", "approach", "--steps", "6",
                                       "--format", "json").out))
    assert {k: run[k] for k in cli} == cli
    assert run["events"] == ["approach"] and run["script"] == ["approach"]
    waiting = client.post("/api/simulate", json={"case": example("groceries"), "steps": 5}).json()
    assert waiting["end"] == "waiting" and waiting["choices"] == ["approach"]


@pytest.mark.parametrize("body, start", [
    ({"steps": -1}, "steps: the step limit"),
    ({"steps": 10**6}, "steps: the step limit"),
    ({"steps": "5"}, "steps: the step limit"),
    ({"events": "approach"}, "events: must be a list"),
])
def test_bad_simulate_requests(client, body, start):
    assert error_of(client.post("/api/simulate", json={"case": example("groceries"), **body}), 422).startswith(start)


# ---------------------------------------------------------------- render, export


def test_render_draws_the_clis_pictures(client, run_cli, tmp_path):
    svg = client.post("/api/render", json=example("groceries"), params={"kind": "map", "format": "svg"})
    assert svg.headers["content-type"].startswith("image/svg+xml")
    run_cli("render", EXAMPLES[0], "-o", tmp_path / "g.svg")
    assert svg.text == (tmp_path / "g.svg").read_text()
    png = client.post("/api/render", json=example("groceries"), params={"kind": "program", "format": "png"})
    assert png.content[:8] == b"\x89PNG\r\n\x1a\n"
    assert error_of(client.post("/api/render", json=example("groceries"), params={"kind": "x"}), 422).startswith("kind:")
    assert error_of(client.post("/api/render", json=example("groceries"), params={"format": "gif"}), 422).startswith("format:")


@pytest.mark.parametrize("fmt, cli_format", [("json", "json"), ("dot", "dot"), ("text", "text"), ("legacy", "legacy")])
def test_export_writes_the_clis_program_files(client, run_cli, fmt, cli_format):
    answer = client.post("/api/export", json=example("spill"), params={"format": fmt})
    assert answer.headers["content-disposition"] == f'attachment; filename="spill-program.{ {"json": "json", "dot": "dot"}.get(fmt, "txt") }"'
    cli = run_cli("synthesize", EXAMPLES[EXAMPLE_NAMES.index("spill")], "--format", cli_format, "--no-feedback")
    assert answer.text.splitlines() == cli.out


def test_export_writes_yasmin_and_the_automaton(client, run_cli, tmp_path):
    xml = client.post("/api/export", json=example("groceries"), params={"format": "yasmin"})
    run_cli("verify", EXAMPLES[0], "--export-yasmin", tmp_path / "g.xml")
    assert xml.text == (tmp_path / "g.xml").read_text() and xml.headers["content-type"].startswith("application/xml")
    svg = client.post("/api/export", json=example("groceries"), params={"format": "svg"})
    assert "<svg" in svg.text
    assert error_of(client.post("/api/export", json=example("groceries"), params={"format": "pdf"}), 422).startswith("format:")


def test_a_loopback_studio_refuses_other_host_names():
    with TestClient(create_app(), base_url="http://evil.example") as c:
        assert c.get("/api").status_code == 400
    with TestClient(create_app(allowed_hosts=None), base_url="http://studio.lan") as c:
        assert c.get("/api").status_code == 200


# ---------------------------------------------------------------- tabula serve


@pytest.fixture
def served(monkeypatch):
    """``tabula serve`` with uvicorn replaced: the calls it got (the app it was handed, the options)."""
    import uvicorn

    calls = []

    def run(app, **options):
        calls.append((app, options))

    monkeypatch.setattr(uvicorn, "run", run)
    return calls


def test_serve_listens_on_loopback_by_default(run_cli, served):
    result = run_cli("serve")
    assert result.code == 0 and served[0][1]["host"] == "127.0.0.1" and served[0][1]["port"] == 8765
    assert result.err == ["tabula serve: the studio is at http://127.0.0.1:8765/ (Ctrl-C stops it)"]
    with TestClient(served[0][0], base_url="http://studio.lan") as c:
        assert c.get("/api").status_code == 400  # a loopback studio answers loopback names only
    with TestClient(served[0][0], base_url="http://localhost:8765") as c:
        assert c.get("/api").status_code == 200


def test_serve_warns_when_bound_elsewhere(run_cli, served):
    result = run_cli("serve", "--host", "0.0.0.0", "--port", "9000")
    assert result.err[0].startswith("tabula serve: warning: listening on 0.0.0.0, not only on this machine")
    assert served[0][1]["host"] == "0.0.0.0" and served[0][1]["port"] == 9000
    with TestClient(served[0][0], base_url="http://studio.lan") as c:
        assert c.get("/api").status_code == 200


def test_serve_opens_a_case_with_its_map(run_cli, served):
    run_cli("serve", EXAMPLES[EXAMPLE_NAMES.index("spill")])
    with TestClient(served[0][0]) as c:
        case = c.get("/api/initial").json()["case"]
        assert case["name"] == "spill"
        assert c.post("/api/synthesize", json=case).json()["program"]["domain"] == "store"


def test_serve_refuses_bad_input(run_cli, served, tmp_path):
    assert run_cli("serve", "--port", "0").err == ["tabula serve: error: --port: must be a port number from 1 to "
                                                  "65535 (got 0)"]
    assert run_cli("serve", tmp_path / "absent.json").code == 2
    legacy = run_cli("serve", next(p for p in REFERENCE_CASES if p.stem.startswith("T1_")))
    assert legacy.code == 2 and "the studio opens tabula-case/1 cases (the API reads both formats)" in legacy.err[0]
    assert served == []


def test_the_studio_doc_shows_every_screenshot_and_they_exist():
    import re

    from conftest import REPO
    from regen_studio import SHOTS, regenerate

    doc = (REPO / "docs" / "studio.md").read_text(encoding="utf-8")
    linked = set(re.findall(r"\(studio/(studio-[a-z-]+\.png)\)", doc))
    assert linked == {f"studio-{name}.png" for name in SHOTS}
    assert regenerate(REPO, check=True) == []
