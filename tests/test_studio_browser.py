"""The studio page in headless Chromium (Debian's /usr/bin/chromium through Playwright): drawing, typing,
synthesizing, and the same programs as the CLI for the four examples.

These tests are part of the default run. Without Chromium they fail (bootstrap.sh installs it): they
never skip. Screenshots of each example are written to build/studio-screenshots/ as test artefacts.
"""

from __future__ import annotations

import json

import pytest

from conftest import EXAMPLES, REPO
from regen_studio import GROCERIES_UTTERANCE, StudioPage, chromium, live_studio

ARTEFACTS = REPO / "build" / "studio-screenshots"
EXAMPLE_PATHS = {p.stem: p for p in EXAMPLES}


@pytest.fixture(scope="module")
def studio_url():
    with live_studio() as base:
        yield base


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    try:
        with chromium(tmp_path_factory.mktemp("chromium-profile")) as context:
            yield context
    except (RuntimeError, ImportError) as exc:
        pytest.fail(f"the studio's browser tests need Chromium and Playwright: {exc}")


@pytest.fixture
def studio(browser, studio_url):
    page = StudioPage(browser, studio_url)
    yield page
    assert page.problems == []
    page.page.close()


@pytest.fixture
def write_case_with_maps(write_case, tmp_path):
    """write_case, with the bundled maps beside the file (as examples/ has them)."""
    (tmp_path / "maps").symlink_to(REPO / "examples" / "maps")
    return write_case


def cli_program(run_cli, path) -> dict:
    result = run_cli("synthesize", path, "--format", "json")
    assert result.code == 0
    return json.loads("\n".join(result.out))


def cli_steps(run_cli, path) -> list[str]:
    lines = run_cli("synthesize", path, "--no-feedback").out
    return [line.strip() for line in lines if line[:4].strip().rstrip(".").isdigit()]


def test_the_page_loads_blank_and_fetches_only_from_the_studio(studio):
    assert studio.page.title() == "Tabula studio"
    assert studio.page.locator("#map-select").input_value() == ""
    assert studio.page.locator("#canvas line.gridline").count() > 10  # the blank grid
    assert [o for o in studio.page.locator("#example-select option").all_inner_texts()][1:] == sorted(EXAMPLE_PATHS)


def test_two_regions_a_polyline_and_an_utterance_give_the_clis_program(studio, run_cli, write_case):
    studio.draw_region("home base", (1, 1), (3, 3))
    studio.draw_region("kitchen", (6, 1), (10, 4), "cabinets")
    studio.add_recording("Say hello.", [(2, 2), (4, 2.5), (8, 2.5)])
    assert studio.synthesize() == "program: 1 step"
    assert studio.steps() == ['1. at kitchen: say("hello")']
    case = studio.case()
    assert case["world"]["regions"] == [
        {"name": "home base", "polygon": [[1, 1], [3, 1], [3, 3], [1, 3]]},
        {"name": "kitchen", "polygon": [[6, 1], [10, 1], [10, 4], [6, 4]], "objects": ["cabinets"]}]
    path = write_case(case)
    assert studio.answer()["program"] == cli_program(run_cli, path)
    assert studio.steps() == cli_steps(run_cli, path)


def test_the_groceries_example_built_from_a_blank_grid(studio, run_cli):
    studio.build_groceries()
    assert studio.page.locator("#parse .clause.event").inner_text().startswith("event clause: “When I arrive”")
    assert "?place" in studio.page.locator("#parse .clause.command").inner_text()  # the hole
    assert studio.synthesize() == "program: 2 steps"
    assert studio.answer()["program"] == cli_program(run_cli, EXAMPLE_PATHS["groceries"])
    assert studio.steps() == ["1. at groceries: grab(groceries) (inferred)", "2. at cabinets: put(groceries, cabinets)"]
    assert studio.page.locator("#program .entry").inner_text() == "on approach: go to groceries"
    assert studio.case()["recordings"][0]["utterance"] == GROCERIES_UTTERANCE
    ARTEFACTS.mkdir(parents=True, exist_ok=True)
    studio.page.screenshot(path=str(ARTEFACTS / "blank-groceries.png"))


@pytest.mark.parametrize("name", sorted(EXAMPLE_PATHS))
def test_each_example_gives_the_clis_program(studio, run_cli, name):
    studio.open_example(name)
    assert studio.synthesize().startswith("program: ")
    assert studio.steps() == cli_steps(run_cli, EXAMPLE_PATHS[name])
    assert studio.answer()["program"] == cli_program(run_cli, EXAMPLE_PATHS[name])
    assert studio.page.locator("#canvas circle.step-dot").count() == len(studio.steps())
    ARTEFACTS.mkdir(parents=True, exist_ok=True)
    studio.page.screenshot(path=str(ARTEFACTS / f"{name}.png"))


def edit_and_wait(studio, selector: str) -> None:
    """Click an edit button and wait for the re-synthesis it starts (the page updates as one edits)."""
    before = int(studio.page.evaluate("() => window.tabulaStudio.seq.synthesize"))
    studio.page.click(selector)
    studio.page.wait_for_selector(f"body[data-answered='{before + 1}']", state="attached")
    studio.idle()


def test_editing_recordings_updates_the_program(studio, run_cli, write_case_with_maps):
    write_case = write_case_with_maps
    studio.open_example("spill")
    studio.synthesize()
    assert studio.page.locator("#program .part").count() == 3
    studio.page.click("[data-tab=recordings]")
    edit_and_wait(studio, '.recording-item[data-index="2"] .rec-remove')
    assert studio.page.locator("#program .part").count() == 2
    assert len(studio.case()["recordings"]) == 2
    assert studio.answer()["program"] == cli_program(run_cli, write_case(studio.case(), "removed.json"))
    edit_and_wait(studio, '.recording-item[data-index="1"] .rec-up')
    assert studio.case()["recordings"][0]["utterance"].startswith("When someone approaches")
    reordered = run_cli("synthesize", write_case(studio.case(), "reordered.json"))
    assert reordered.code == 2  # the drive now hangs from a branch's start: the CLI's one-line error, on the page too
    assert studio.page.inner_text("#status") == reordered.err[-1].removeprefix("tabula synthesize: ")
    edit_and_wait(studio, '.recording-item[data-index="0"] .rec-down')
    assert studio.answer()["program"] == cli_program(run_cli, write_case(studio.case(), "back.json"))


def test_verify_shows_the_counterexample_and_simulates_it(studio):
    studio.open_example("groceries")
    studio.synthesize()
    studio.page.click("[data-tab=verify]")
    studio.page.fill("#properties", "always (put -> carrying)\neventually at(kitchen)")
    studio.page.click("#verify")
    studio.page.wait_for_selector(".cx-show")
    assert studio.page.locator(".properties .verdict").all_inner_texts() == ["holds", "FAILS"]
    assert studio.page.inner_text(".cx-events") == "events: -"
    studio.page.click(".cx-simulate")
    studio.page.wait_for_selector(".sim-end")
    assert studio.page.inner_text(".sim-end") == "end: waiting at home base for approach"
    studio.page.click(".sim-event[data-token=approach]")
    studio.page.wait_for_selector("#sim-result td:text-is('moveTo(groceries)')")
    assert studio.page.locator("#canvas circle.robot").count() == 1


def test_errors_show_as_the_clis_one_line_messages(studio):
    studio.draw_region("a", (1, 1), (5, 5))
    studio.draw_region("b", (3, 3), (7, 7))
    studio.add_recording("", [(2, 2), (6, 6)])
    status = studio.synthesize()
    assert status.startswith("error: world.regions[1].polygon: ") and "overlaps region 'a'" in status


def test_save_gives_the_file_the_cli_reads(studio, run_cli, tmp_path):
    studio.open_example("hospital")
    with studio.page.expect_download() as download:
        studio.page.click("#case-save")
    saved = tmp_path / "hospital.json"
    download.value.save_as(saved)
    assert json.loads(saved.read_text())["recordings"] == json.loads(EXAMPLE_PATHS["hospital"].read_text())["recordings"]
    (tmp_path / "maps").symlink_to(REPO / "examples" / "maps")
    assert run_cli("validate", saved).code == 0
    assert cli_program(run_cli, saved) == cli_program(run_cli, EXAMPLE_PATHS["hospital"])


def test_a_ros_map_can_be_uploaded(studio):
    maps = REPO / "examples" / "maps"
    studio.page.set_input_files("#map-upload", [str(maps / "store.yaml"), str(maps / "store.pgm")])
    studio.page.wait_for_selector("#status:has-text('map store.pgm: 608×384 pixels at 0.05 m')")
    assert studio.page.locator("#map-select").input_value() == "store.pgm"
    assert studio.page.locator("#canvas image").count() == 1


def test_a_polygon_can_be_drawn_moved_and_deleted(studio):
    studio.tool("poly")
    for corner in [(1, 1), (4, 1), (4, 3), (1, 3)]:
        studio.page.mouse.click(*studio.screen(*corner))
    studio.page.locator("#canvas").focus()
    studio.page.keyboard.press("Enter")
    assert studio.case()["world"]["regions"][0]["polygon"] == [[1, 1], [4, 1], [4, 3], [1, 3]]
    studio.tool("select")
    studio.drag([(2, 2), (4, 2.2)])  # moved by whole snap steps: 2 m right
    assert studio.case()["world"]["regions"][0]["polygon"] == [[3, 1], [6, 1], [6, 3], [3, 3]]
    studio.page.locator("#canvas").focus()
    studio.page.keyboard.press("Delete")
    assert studio.case()["world"]["regions"] == []


def test_a_sketch_by_clicking_regions_and_an_avoid_region(studio, run_cli, write_case):
    studio.draw_region("home base", (1, 1), (3, 3))
    studio.draw_region("hallway", (4, 1), (8, 3))
    studio.draw_region("spill", (5, 1.5), (6, 2.5))
    studio.page.check('.region-item[data-index="2"] .region-avoid')
    studio.page.click("[data-tab=recordings]")
    studio.page.click("#add-recording")
    studio.tool("regions")
    for point in [(2, 2), (7.5, 2.5)]:
        studio.page.mouse.click(*studio.screen(*point))
    assert studio.page.inner_text(".recording-item .sketch-summary") == "sketch: home base → hallway"
    assert studio.synthesize() == "program: 1 step"
    case = studio.case()
    assert case["world"]["regions"][2]["avoid"] is True and case["recordings"][0]["sketch"] == ["home base", "hallway"]
    assert studio.answer()["program"] == cli_program(run_cli, write_case(case))


def test_new_parse_keys_and_program_marks_show_up(studio):
    """Whatever the parse and the program JSON add (constraints, unused words, marks) is shown as it comes."""
    def parse(route):
        hints = {"clauses": [{"text": "never go to the spill", "kind": "command", "commands": [], "detached": [],
                              "constraints": [{"kind": "avoid", "places": ["spill"], "property": "always !at(spill)"}],
                              "unused": [{"word": "printot", "kind": "object", "suggestions": ["printout"]}]}]}
        route.fulfill(json={"hints": hints})

    def synthesize(route):
        answer = route.fetch().json()
        for part in answer["steps"]:
            for step in part["steps"]:
                for action in step["actions"]:
                    action["mark"] = "said"
        route.fulfill(json=answer)

    studio.page.route("**/api/parse", parse)
    studio.page.route("**/api/synthesize*", synthesize)
    studio.open_example("groceries")
    studio.page.click("[data-tab=recordings]")
    studio.page.wait_for_selector("#parse dt:text-is('constraints')")
    assert "places: spill; property: \"always !at(spill)\"" in studio.page.inner_text("#parse")
    assert "word: \"printot\"" in studio.page.inner_text("#parse")
    studio.synthesize()
    assert studio.page.locator("#program .mark.said").count() == 2


def test_pictures_and_downloads_are_the_clis(studio, run_cli):
    studio.open_example("groceries")
    studio.synthesize()
    studio.page.click("[data-tab=pictures]")
    studio.page.wait_for_function("() => document.getElementById('picture-program').naturalWidth > 0"
                                  " && document.getElementById('picture-map').naturalWidth > 0")
    studio.page.click("[data-tab=program]")
    with studio.page.expect_download() as download:
        studio.page.click("[data-export=dot]")
    assert download.value.suggested_filename == "groceries-program.dot"
    dot = open(download.value.path(), encoding="utf-8").read().splitlines()
    assert dot == run_cli("synthesize", EXAMPLE_PATHS["groceries"], "--format", "dot", "--no-feedback").out


def test_a_domain_file_and_a_case_file_can_be_opened(studio, tmp_path):
    domain = tmp_path / "mine.json"
    domain.write_text(json.dumps({"name": "mine", "extends": "home"}))
    studio.page.set_input_files("#domain-upload", str(domain))
    studio.page.wait_for_selector("#status:has-text('domain mine.json uploaded')")
    assert studio.page.locator("#domain-select").input_value() == "mine.json"
    studio.page.set_input_files("#case-open", str(EXAMPLE_PATHS["tidy"]))
    studio.page.wait_for_selector("#status:has-text('opened tidy')")
    assert studio.page.locator(".region-item").count() == 5
    assert studio.page.locator("#map-select").input_value() == "maps/map_small.pgm"


def test_the_program_shows_the_constraints_it_keeps(studio, run_cli):
    """A spoken constraint is shown with the program (the text form's keeps: line), not only in its JSON."""
    path = REPO / "tests" / "cases" / "avoid_kitchen.json"
    studio.page.set_input_files("#case-open", str(path))
    studio.page.wait_for_selector("#status:has-text('opened avoid_kitchen')")
    assert studio.synthesize().startswith("program: ")
    keeps = [line for line in run_cli("synthesize", path).out if line.startswith("keeps: ")]
    assert keeps == ['keeps: always !at(kitchen) (said: "don\'t go into the kitchen")']
    assert studio.page.locator("#program .keeps").all_inner_texts() == keeps
    assert "kitchen" not in " ".join(studio.steps())
