// SPDX-License-Identifier: GPL-2.0-only
// MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
// End-to-end test of the explorer in a real browser: Debian's chromium, driven by
// playwright-core.  It starts the server, colours by speed and picks the granular column,
// checks that the menu and the frames agree on the colouring and that the canvas moves,
// lowers K with the slider and sees the heap flatten (from the server's /api/state), provokes
// a blow-up with a huge K and a big time step, sees the explanation and the scene running
// again, checks the sliders' words, the map's labels and click, that a preset from the
// material menu loads and that a recording's frames and movies look like the canvas, and
// saves screenshots into $OUT (default: ./explorer-e2e).
// Exit codes: 0 passed, 1 failed, 77 skipped (no chromium).

import { execFileSync, spawn } from "node:child_process";
import { existsSync, mkdirSync, mkdtempSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, "..", "..");
const out = process.env.OUT || path.join(process.cwd(), "explorer-e2e");
const chromium_path = process.env.CHROMIUM || "/usr/bin/chromium";
mkdirSync(out, { recursive: true });

if (!existsSync(chromium_path)) {
  console.log(`SKIPPED: no chromium at ${chromium_path} (make setup installs Debian's)`);
  process.exit(77);
}
const { chromium } = await import("playwright-core");

const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));
function check(condition, what) {
  if (!condition) throw new Error(`FAILED: ${what}`);
  console.log(`ok: ${what}`);
}

// -- the server ---------------------------------------------------------------------
const workdir = mkdtempSync(path.join(tmpdir(), "explorer-e2e-"));
const server = spawn("/usr/bin/python3", ["-m", "meso_luciani.explorer", "--port", "0", "--scene", "pour",
                                          "--workdir", workdir],
                     { env: { ...process.env, PYTHONPATH: path.join(root, "python") },
                       stdio: ["ignore", "pipe", "inherit"] });
const [url, token] = await new Promise((resolve, reject) => {
  let text = "";
  const timer = setTimeout(() => reject(new Error("the server printed no URL in 30 s")), 30000);
  server.stdout.on("data", (chunk) => {
    text += chunk;
    const match = text.match(/(http:\/\/127\.0\.0\.1:\d+\/)\?token=([\w-]+)/);
    if (match) { clearTimeout(timer); resolve([match[1], match[2]]); }
  });
  server.on("exit", (code) => reject(new Error(`the server exited with ${code}`)));
});
console.log(`server at ${url}`);
const state = async () => (await fetch(`${url}api/state?token=${token}`)).json();

let browser;
let failed = false;
try {
  browser = await chromium.launch({
    executablePath: chromium_path, headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
           "--disable-background-networking", "--disable-component-update", "--disable-sync"],
  });
  const page = await browser.newPage({ viewport: { width: 1400, height: 800 } });
  page.on("pageerror", (error) => { console.log(`page error: ${error}`); failed = true; });
  await page.goto(`${url}?token=${token}`);
  await page.waitForFunction(() => document.querySelectorAll("#scene option").length >= 5);
  await page.waitForFunction(() => document.querySelectorAll("#map-zones li").length >= 5);
  const legend = await page.evaluate(() => document.getElementById("map-zones").textContent);
  check(["A1", "A2", "A3", "B1", "B2"].every((zone) => legend.includes(`${zone}: `)) &&
        /granular/.test(legend), "the map legend says what each zone code means");

  // colour by speed, then pick the granular column (the server started with the pour, so this
  // is a fresh start): the new scene's frames keep the colouring the menu shows
  await page.selectOption("#colour", "speed");
  await sleep(300);
  await page.selectOption("#scene", "granular-column");
  await page.waitForFunction(() => /granular-column: \d+ particles/.test(
    document.getElementById("status").textContent));
  await sleep(1500);
  const shown = await page.evaluate(() => document.getElementById("colour").value);
  const served = (await state()).status.colour;
  check(shown === "speed" && served === "speed",
        `after a scene change the menu and the frames agree: menu ${shown}, frames ${served}`);
  const pixels = () => page.evaluate(() => {
    const c = document.getElementById("canvas");
    const data = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    let sum = 0;
    for (let i = 0; i < data.length; i += 4) sum = (sum * 31 + data[i] + 7 * data[i + 1]) % 1000000007;
    return sum;
  });
  const first = await pixels();
  await sleep(250);
  const second = await pixels();
  check(first !== second, "the canvas changes between two frames");
  const ground = await page.evaluate(() => {
    const c = document.getElementById("canvas");
    return Array.from(c.getContext("2d").getImageData(2, c.height - 1, 1, 1).data.slice(0, 3));
  });
  check(ground.join() === "139,90,43", `the ground is drawn under the scene (${ground})`);
  await page.screenshot({ path: path.join(out, "1-granular-column.png") });

  // frames per second, as the page counts them
  await sleep(1500);
  const fps = await page.evaluate(() => {
    const m = document.getElementById("status").textContent.match(/(\d+) frames\/s/);
    return m ? Number(m[1]) : 0;
  });
  check(fps >= 20, `the page draws ${fps} frames per second (>= 20)`);

  // the column settles, then K goes to the slider's low end: the heap flattens
  await sleep(2500);
  const before = (await state()).status.heap;
  await page.focus("#K");
  await page.keyboard.press("Home");
  await page.waitForFunction(() => Number(document.getElementById("K-value").textContent) < 1);
  await sleep(4000);
  const after = (await state()).status;
  check(after.params.K < 1, `the running simulation took the slider's K (${after.params.K})`);
  check(after.heap.height < 0.7 * before.height,
        `the heap flattens: height ${before.height.toFixed(2)} -> ${after.heap.height.toFixed(2)}`);
  await page.screenshot({ path: path.join(out, "2-low-K.png") });

  // a blow-up: huge K, big time step
  const restarts = (await state()).restarts;
  await page.focus("#dt");
  await page.keyboard.press("End");
  await page.focus("#K");
  await page.keyboard.press("End");
  await page.waitForFunction(() => /blew up/.test(document.getElementById("message").textContent),
                             null, { timeout: 20000 });
  const message = await page.textContent("#message");
  const atBlowup = await pixels();
  check(/time step is too large for K = |something else pushed/.test(message) && /dt_c = /.test(message),
        `the page explains: "${message.slice(0, 140)}..."`);
  await page.screenshot({ path: path.join(out, "3-blow-up.png") });
  // the scene runs again, with its own parameters
  let again = await state();
  for (let k = 0; k < 100 && !(again.restarts > restarts && again.status.steps > 0); k++) {
    await sleep(200);
    again = await state();
  }
  check(again.restarts > restarts, `the worker restarted (${again.restarts} restarts)`);
  const steps0 = again.status.steps;
  await sleep(1000);
  const steps1 = (await state()).status.steps;
  check(steps1 > steps0 && (await state()).status.params.K === 2000,
        `the scene runs again at its own K (steps ${steps0} -> ${steps1})`);
  const third = await pixels();
  await sleep(250);
  const fourth = await pixels();
  check(third !== atBlowup && third !== fourth, "the canvas shows the scene moving again");
  await page.screenshot({ path: path.join(out, "4-running-again.png") });

  // every slider says in plain words what it is, its unit and what raising it does
  const explained = await page.evaluate(() => ["K", "Z", "De", "Dv", "ambient", "gravity", "dt"]
    .map((name) => document.getElementById(`${name}-explain`)?.textContent || ""));
  check(explained.every((text) => /unit/.test(text) && /Raise it/.test(text)),
        "every slider has an explanation with its unit and what raising it does");
  // the map's axes are labelled with the value of every column and row
  const axes = await page.evaluate(() => ({ ...document.getElementById("map").dataset }));
  check(axes.columns === "30 119 475 1893 7536 30000" && axes.rows === "1 1.32 1.74 2.3 3.03 4",
        `the map labels its columns (K ${axes.columns}) and rows (Rs ${axes.rows})`);
  // a click on a cell sets every parameter the map was measured with (Z 3, not the scene's 20)
  const box = await page.evaluate(() => {
    const c = document.getElementById("map");
    return { w: (c.width - 34) / 6, h: (c.height - 36) / 6 };
  });
  await page.click("#map", { position: { x: 34 + 0.5 * box.w, y: 0.5 * box.h } });
  let clicked = (await state()).status.params || {};
  for (let k = 0; k < 30 && clicked.Z !== 3; k++) {
    await sleep(200);
    clicked = (await state()).status.params || {};
  }
  check(clicked.K === 30 && clicked.Z === 3 && clicked.De === 1 && clicked.Dv === 4 &&
        clicked.ambient === 0.5 && clicked.gravity === 1 && Math.abs(clicked.dt / 0.0016131 - 1) < 1e-3,
        `a click on the map's K 30, Rs 4 cell sets K ${clicked.K}, Z ${clicked.Z}, ` +
        `De ${clicked.De}, Dv ${clicked.Dv}, ambient ${clicked.ambient}, gravity ${clicked.gravity}, ` +
        `dt ${clicked.dt}`);

  // the material menu offers the seven presets; choosing one loads its file's law into the
  // running scene and says what it does
  const offered = await page.evaluate(() =>
    [...document.getElementById("preset").options].map((o) => o.value).filter((v) => v));
  check(offered.join() === "gas,runny_fluid,honey,dry_sand,moist_sand,toothpaste,dough",
        `the material menu offers the presets (${offered.join(", ")})`);
  await page.selectOption("#preset", "honey");
  let honey = (await state()).status.params || {};
  for (let k = 0; k < 30 && honey.Z !== 15; k++) {
    await sleep(200);
    honey = (await state()).status.params || {};
  }
  const said = await page.evaluate(() => document.getElementById("preset-explain").textContent);
  check(honey.K === 30 && honey.Z === 15 && honey.De === 1 && honey.Dv === 1 && honey.ambient === 0.1,
        `the honey preset sets K ${honey.K}, Z ${honey.Z}, De ${honey.De}, Dv ${honey.Dv}, ` +
        `ambient ${honey.ambient}`);
  check(/^honey: /.test(said), `the page says what honey does ("${said.slice(0, 60)}...")`);
  await sleep(1000);
  const kSlider = await page.evaluate(() => document.getElementById("K-value").textContent);
  check(kSlider === "30.0", `the K slider follows the preset (${kSlider})`);
  await page.screenshot({ path: path.join(out, "5-honey.png") });

  // a recording looks like the page: paused, the canvas as a PNG, then 100 recorded frames;
  // its first PNG, GIF and MP4 frames against the canvas (compare_recording.py)
  await page.click("#pause");
  await sleep(1500);
  const canvasPng = await page.evaluate(() => document.getElementById("canvas").toDataURL("image/png"));
  writeFileSync(path.join(out, "6-canvas.png"), Buffer.from(canvasPng.split(",")[1], "base64"));
  await page.click("#record");
  let told = "";
  for (let k = 0; k < 150 && !/movie\.mp4/.test(told); k++) {
    await sleep(200);
    told = ((await state()).message || {}).text || "";
  }
  check(/movie\.gif .* and movie\.mp4 .* written/.test(told), `the recording's movies are written: "${told}"`);
  const folder = path.join(workdir, told.split(":")[0]);
  const compared = JSON.parse(execFileSync("/usr/bin/python3",
    [path.join(here, "compare_recording.py"), path.join(out, "6-canvas.png"), folder]).toString());
  // within 2 (measured 0.4-0.5), where the canvas upside down is 16 away and in swapped
  // colours (red for blue) 5.5: a recording framed or coloured otherwise fails
  check(compared.png < 2 && compared.gif < 2 && compared.mp4 < 2 &&
        compared.upside_down > 2 && compared.other_colours > 2,
        `the recording looks like the page (mean RGB distance: PNG ${compared.png.toFixed(2)}, ` +
        `GIF ${compared.gif.toFixed(2)}, MP4 ${compared.mp4.toFixed(2)}; the canvas upside down ` +
        `${compared.upside_down.toFixed(2)}, in swapped colours ${compared.other_colours.toFixed(2)})`);
  check(compared.sizes.gif.join("x") === "1728x720" && compared.sizes.mp4.join("x") === "1728x720",
        `the movies are 720p (${compared.sizes.gif.join("x")}, ${compared.sizes.mp4.join("x")})`);
  await page.click("#pause");

  // a page of another origin, even one that knows the token, cannot connect or read
  const foreign = await browser.newPage();
  await foreign.goto("data:text/html,<title>elsewhere</title>");
  const attempt = await foreign.evaluate(async ([base, secret]) => {
    const socket = await new Promise((resolve) => {
      const ws = new WebSocket(`${base.replace("http", "ws")}ws?token=${secret}`);
      ws.onopen = () => { ws.close(); resolve("open"); };
      ws.onerror = () => resolve("refused");
      setTimeout(() => resolve("timeout"), 5000);
    });
    let read = "refused";
    try {
      const response = await fetch(`${base}api/state?token=${secret}`);
      read = `read ${response.status}`;
    } catch (error) {
      read = "refused";
    }
    return { socket, read };
  }, [url, token]);
  check(attempt.socket === "refused", `a foreign page's websocket is refused (${attempt.socket})`);
  check(attempt.read === "refused", `a foreign page cannot read the state (${attempt.read})`);
  await foreign.close();
} catch (error) {
  console.log(String(error.stack || error));
  failed = true;
} finally {
  if (browser) await browser.close();
  server.kill("SIGTERM");
  await sleep(500);
  server.kill("SIGKILL");
}
console.log(failed ? "explorer e2e: FAILED" : `explorer e2e: passed; screenshots in ${out}`);
process.exit(failed ? 1 : 0);
