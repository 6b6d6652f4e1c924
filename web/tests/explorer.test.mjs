// Browser tests of the explorer page (issue 11): Debian's Chromium driven by playwright-core
// against a running `stablegrasp serve` (web/ci.sh starts it). The independent source for
// every number on the page is the CLI run beside it: `stablegrasp equilibria --json` for the
// same design.
//
// Environment: EXPLORER_URL (the server's page), STABLEGRASP_BIN (the binary), SCREENSHOTS
// (a folder for the screenshots), CHROMIUM (default /usr/bin/chromium).

import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { mkdirSync, mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { chromium } from "playwright-core";

const URL_ = process.env.EXPLORER_URL ?? "http://127.0.0.1:8731/";
const BIN = process.env.STABLEGRASP_BIN ?? "../target/release/stablegrasp";
const SHOTS = process.env.SCREENSHOTS ?? "../target/screenshots";
const CHROMIUM = process.env.CHROMIUM ?? "/usr/bin/chromium";
const ARGS = [
  "--headless",
  "--no-sandbox",
  "--disable-gpu",
  "--disable-quic",
  "--no-first-run",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
];

let context;
let profile;

before(async () => {
  mkdirSync(SHOTS, { recursive: true });
  profile = mkdtempSync(path.join(tmpdir(), "stablegrasp-chromium-"));
  context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    args: ARGS,
    viewport: { width: 1500, height: 1400 },
  });
});

after(async () => {
  await context?.close();
  if (profile) rmSync(profile, { recursive: true, force: true });
});

// The CLI's equilibria for a design given as query parameters (the page's URL).
function cliEquilibria(search) {
  const sets = [];
  for (const [k, v] of new URLSearchParams(search)) {
    if (k !== "x" && k !== "y" && k !== "equilibrium") sets.push("--set", `${k}=${v}`);
  }
  return JSON.parse(execFileSync(BIN, ["equilibria", "--json", ...sets], { encoding: "utf8" }));
}

// The CLI's message for a design it refuses (exit code 2), without "error: ".
function cliError(sets) {
  try {
    execFileSync(BIN, ["equilibria", ...sets.flatMap((s) => ["--set", s])], { stdio: "pipe" });
  } catch (e) {
    assert.equal(e.status, 2);
    return e.stderr.toString().trim().replace(/^error: /, "");
  }
  assert.fail(`the CLI accepted ${sets}`);
}

const generation = (page) => page.evaluate(() => Number(document.body.dataset.generation || 0));

// Wait until the page has finished an update after generation `since`.
async function updated(page, since) {
  await page.waitForFunction((g) => Number(document.body.dataset.generation || 0) > g, since, {
    timeout: 20000,
  });
}

async function openPage(search = "") {
  const page = await context.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(new URL(search, URL_).href);
  await updated(page, 0);
  page.jsErrors = errors;
  return page;
}

// The table's rows: data-y and data-stable.
const rows = (page) =>
  page.$$eval("#equilibria tbody tr[data-y]", (trs) =>
    trs.map((tr) => ({ y: Number(tr.dataset.y), stable: tr.dataset.stable === "true" })),
  );

// The page's readout must be the CLI's equilibria, exactly (the JSON's shortest round-trip
// numbers survive the page unchanged).
async function assertReadoutIsCli(page) {
  const search = new URL(page.url()).search;
  const cli = cliEquilibria(search).equilibria.map((e) => ({ y: e.y, stable: e.stable }));
  assert.deepEqual(await rows(page), cli, `readout for ${search}`);
}

const mapReady = (page) =>
  page.waitForFunction(() => document.querySelector("#map #plot-area-map rect") && document.querySelector("#map-marker"), null, {
    timeout: 20000,
  });

test("the page loads with the CLI's equilibria and four figures", async () => {
  const page = await openPage();
  await mapReady(page);
  await assertReadoutIsCli(page);
  assert.ok((await rows(page)).length > 0);
  for (const id of ["drawing", "pullout", "landscape", "map"]) {
    const children = await page.$eval(`svg#${id}`, (s) => s.childElementCount);
    assert.ok(children > 3, `svg#${id} has ${children} children`);
  }
  // Every control of a design parameter is named by its symbol.
  const names = await page.$$eval("#params input", (els) => [...new Set(els.map((e) => e.name))]);
  assert.deepEqual(names, ["L0", "L1", "L2", "r1", "r2", "d", "Rph", "theta2_ml", "K", "theta2_0", "Fa", "Robj"]);
  await page.screenshot({ path: path.join(SHOTS, "explorer-default.png"), fullPage: true });
  assert.deepEqual(page.jsErrors, []);
  await page.close();
});

test("moving the Rph slider updates the readout to the CLI's and redraws the finger", async () => {
  const page = await openPage();
  const before = await page.$eval("svg#drawing", (s) => s.innerHTML);
  const slider = page.locator('input[type="range"][name="Rph"]');
  const box = await slider.boundingBox();
  const g = await generation(page);
  await page.mouse.click(box.x + box.width * 0.18, box.y + box.height / 2);
  await updated(page, g);
  const rph = await page.inputValue("#num-Rph");
  assert.notEqual(rph, "140");
  assert.match(page.url(), new RegExp(`Rph=${rph}(&|$)`));
  await assertReadoutIsCli(page);
  const after = await page.$eval("svg#drawing", (s) => s.innerHTML);
  assert.notEqual(after, before, "the drawing did not change");
  await page.screenshot({ path: path.join(SHOTS, "explorer-rph-slider.png"), fullPage: true });

  // Slider change -> redraw: ten steps with the keyboard, each timed in the page from the
  // input event to the table, the drawing and the curve being redrawn.
  await slider.focus();
  const timings = [];
  for (let k = 0; k < 10; k++) {
    const g = await generation(page);
    await page.keyboard.press(k % 2 ? "ArrowLeft" : "ArrowRight");
    await updated(page, g);
    timings.push(await page.evaluate(() => window.explorerTimings.at(-1)));
    await assertReadoutIsCli(page);
  }
  const median = (key) => {
    const v = timings.map((t) => t[key]).sort((a, b) => a - b);
    return v[Math.floor(v.length / 2)];
  };
  const worst = (key) => Math.max(...timings.map((t) => t[key]));
  const line = ["equilibria", "drawing", "pullout", "landscape"]
    .map((k) => `${k} median ${median(k).toFixed(0)} ms (max ${worst(k).toFixed(0)})`)
    .join(", ");
  console.log(`slider change -> redraw: ${line}`);
  for (const k of ["equilibria", "drawing", "pullout"]) {
    assert.ok(median(k) < 100, `${k}: median ${median(k)} ms, target < 100 ms`);
  }
  assert.deepEqual(page.jsErrors, []);
  await page.close();
});

test("the URL round-trips the design", async () => {
  const page = await openPage();
  let g = await generation(page);
  await page.fill("#num-Robj", "30");
  await updated(page, g);
  g = await generation(page);
  await page.check("#special-theta2_ml");
  await updated(page, g);
  g = await generation(page);
  await page.fill("#num-K", "25.5");
  await updated(page, g);
  const url = page.url();
  const q = new URL(url).searchParams;
  assert.equal(q.get("Robj"), "30");
  assert.equal(q.get("theta2_ml"), "none");
  assert.equal(q.get("K"), "25.5");
  await assertReadoutIsCli(page);
  const readout = await rows(page);
  await page.close();

  const again = await openPage(new URL(url).search);
  assert.equal(await again.inputValue("#num-Robj"), "30");
  assert.equal(await again.inputValue("#num-K"), "25.5");
  assert.equal(await again.inputValue("#num-theta2_ml"), "none");
  assert.ok(await again.isChecked("#special-theta2_ml"));
  assert.equal(await again.inputValue('input[type="range"][name="Robj"]'), "30");
  assert.equal(again.url(), url);
  assert.deepEqual(await rows(again), readout);
  await again.close();
});

test("a click on the map moves the design there", async () => {
  const page = await openPage();
  await mapReady(page);
  // Where to click: 30% across and 25% down the plotting area, in screen pixels, and the
  // design values there from the axes (cells centred on the grid: the frame reaches half a
  // cell beyond the first and last value).
  const target = await page.evaluate(() => {
    const svg = document.querySelector("#map");
    const r = svg.querySelector("#plot-area-map rect");
    const [x, y, w, h] = ["x", "y", "width", "height"].map((a) => Number(r.getAttribute(a)));
    const p = new DOMPoint(x + 0.3 * w, y + 0.25 * h).matrixTransform(svg.getScreenCTM());
    return { x: p.x, y: p.y };
  });
  const [rphFrom, rphTo, rphN] = [80, 250, 60];
  const [mlFrom, mlTo, mlN] = [-0.2, 1.4, 60];
  const hx = (rphTo - rphFrom) / (rphN - 1) / 2;
  const hy = (mlTo - mlFrom) / (mlN - 1) / 2;
  const expectRph = rphFrom - hx + 0.3 * (rphTo - rphFrom + 2 * hx);
  const expectMl = mlTo + hy - 0.25 * (mlTo - mlFrom + 2 * hy);
  const markerBefore = await page.$eval("#map-marker circle", (c) => c.getAttribute("cx"));
  const g = await generation(page);
  await page.mouse.click(target.x, target.y);
  await updated(page, g);
  const rph = Number(await page.inputValue("#num-Rph"));
  const ml = Number(await page.inputValue("#num-theta2_ml"));
  // Within a screen pixel of the click (the plot is drawn at about 1 px per 0.3 mm / 0.003 rad).
  assert.ok(Math.abs(rph - expectRph) < 1.0, `Rph ${rph}, expected ${expectRph}`);
  assert.ok(Math.abs(ml - expectMl) < 0.01, `θ2ML ${ml}, expected ${expectMl}`);
  await assertReadoutIsCli(page);
  await page.waitForFunction(
    (cx) => document.querySelector("#map-marker circle")?.getAttribute("cx") !== cx,
    markerBefore,
  );
  await page.screenshot({ path: path.join(SHOTS, "explorer-map-click.png"), fullPage: true });
  assert.deepEqual(page.jsErrors, []);
  await page.close();
});

test("a bad value shows the CLI's message on the page", async () => {
  const page = await openPage();
  assert.ok(await page.isHidden("#error"));
  const g = await generation(page);
  await page.fill("#num-Robj", "-5");
  await updated(page, g);
  assert.ok(await page.isVisible("#error"));
  assert.equal((await page.textContent("#error")).trim(), cliError(["Robj=-5"]));
  await page.screenshot({ path: path.join(SHOTS, "explorer-bad-value.png"), fullPage: true });
  // A good value clears it.
  const g2 = await generation(page);
  await page.fill("#num-Robj", "25");
  await updated(page, g2);
  assert.ok(await page.isHidden("#error"));
  await assertReadoutIsCli(page);
  assert.deepEqual(page.jsErrors, []);
  await page.close();
});

test("choosing an equilibrium draws it as `draw --equilibrium N` does", async () => {
  const page = await openPage();
  const n = (await rows(page)).length;
  assert.ok(n >= 2, "the default design has two equilibria");
  const g = await generation(page);
  await page.selectOption("#equilibrium-select", "1");
  await updated(page, g);
  assert.equal(new URL(page.url()).searchParams.get("equilibrium"), "1");
  const caption = await page.$eval("svg#drawing", (s) => s.textContent);
  assert.match(caption, /equilibrium 1 \(/);
  // `draw` numbers the closed form's equilibria (free, limit); the table also lists the general
  // model's others (corner, power), which it does not number.
  const [drawn, first] = await page.$$eval("#equilibria tbody tr", (trs) => [
    trs.findIndex((tr) => tr.classList.contains("drawn")),
    trs.findIndex((tr) => tr.dataset.state === "free" || tr.dataset.state === "limit"),
  ]);
  assert.ok(first >= 0);
  assert.equal(drawn, first);
  await page.close();
});
