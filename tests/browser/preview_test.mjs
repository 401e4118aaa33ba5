// The live preview end to end in headless Chromium: slrender --serve on a free port, the page
// refused without its token and loaded with it, the shader edited, a slider moved, a broken
// shader typed; screenshots for the docs.
//   node preview_test.mjs SLRENDER [SCREENSHOT_DIR]
import { spawn } from "node:child_process";
import { mkdirSync } from "node:fs";
import path from "node:path";
import { chromium } from "playwright-core";

const slrender = process.argv[2];
const shots = process.argv[3] || "";
const chromiumPath = process.env.CHROMIUM || "/usr/bin/chromium";
if (!slrender) {
  console.error("usage: node preview_test.mjs SLRENDER [SCREENSHOT_DIR]");
  process.exit(2);
}

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
  if (!ok) failures++;
}

// Starts the server and resolves with its URL once it says where it listens.
function startServer() {
  const child = spawn(slrender, ["--serve", "0"], { stdio: ["ignore", "pipe", "pipe"] });
  let err = "";
  child.stderr.on("data", (d) => (err += d));
  const url = new Promise((resolve, reject) => {
    let out = "";
    const timer = setTimeout(() => reject(new Error("slrender did not start within 20 s: " + err)), 20000);
    child.stdout.on("data", (d) => {
      out += d;
      const m = /preview at (http:\/\/127\.0\.0\.1:\d+\/\?token=[0-9a-f]{32}) /.exec(out);
      if (m) { clearTimeout(timer); resolve(m[1]); }
    });
    child.on("exit", (code) => reject(new Error(`slrender --serve exited (${code}): ${err}`)));
    child.on("error", (e) => reject(new Error(`cannot run ${slrender}: ${e.message}`)));
  });
  return { child, url };
}

// Waits for the page to apply one more answer than `before`; returns the new count.
async function nextRender(page, before) {
  await page.waitForFunction((n) => +(document.body.dataset.renders || 0) > n, before, { timeout: 15000 });
  return page.evaluate(() => +document.body.dataset.renders);
}
const renders = (page) => page.evaluate(() => +(document.body.dataset.renders || 0));
const imageSrc = (page) => page.$eval("#image", (img) => img.getAttribute("src") || "");

// The mean absolute difference of two PNG data URLs' pixels, decoded by the browser itself.
async function pixelDifference(page, a, b) {
  return page.evaluate(async ([a, b]) => {
    const load = (src) => new Promise((ok, bad) => { const i = new Image(); i.onload = () => ok(i); i.onerror = bad; i.src = src; });
    const [ia, ib] = await Promise.all([load(a), load(b)]);
    const w = Math.min(ia.width, ib.width), h = Math.min(ia.height, ib.height);
    const px = (img) => {
      const c = document.createElement("canvas");
      c.width = w; c.height = h;
      const g = c.getContext("2d");
      g.drawImage(img, 0, 0, w, h);
      return g.getImageData(0, 0, w, h).data;
    };
    const pa = px(ia), pb = px(ib);
    let sum = 0;
    for (let k = 0; k < pa.length; k++) if (k % 4 !== 3) sum += Math.abs(pa[k] - pb[k]);
    return sum / (w * h * 3);
  }, [a, b]);
}

const { child, url: urlPromise } = startServer();
let browser;
try {
  const url = await urlPromise;
  console.log(`slrender serves ${url}`);
  browser = await chromium.launch({ executablePath: chromiumPath, headless: true, args: ["--no-sandbox"] });
  const page = await browser.newPage({ viewport: { width: 1400, height: 860 } });
  const consoleErrors = [];
  page.on("pageerror", (e) => consoleErrors.push(String(e)));
  page.on("console", (m) => { if (m.type() === "error") consoleErrors.push(m.text()); });

  // 0. Without the token in its address the page gets nothing from the server, and says so.
  await page.goto(url.replace(/\?.*/, ""));
  await page.waitForFunction(() => /token/.test(document.getElementById("status").textContent), null, { timeout: 15000 });
  check(!(await page.inputValue("#source")), "without the token the page gets no shader");
  check(!(await imageSrc(page)), "without the token the page gets no image");
  consoleErrors.length = 0;  // the browser logs the refused requests

  // 1. With it (the address slrender printed), the page opens with the brick shader rendered.
  await page.goto(url);
  let n = await nextRender(page, 0);
  const first = await imageSrc(page);
  check(first.startsWith("data:image/png;base64,"), "the page shows the rendered brick");
  check((await page.inputValue("#source")).includes("surface brick"), "the editor holds the brick shader");
  check(await page.locator('[data-param="Cbrick"][data-control="color"]').count() === 1, "Cbrick has a colour picker");
  check(await page.locator('[data-param="Ka"][data-control="slider"]').count() === 1, "Ka (default 1, not a switch's name) has a slider");
  check((await page.textContent("#scene")).includes("distantlight"), "the page names the scene's lights");

  // 2. Edit the shader: a new parameter that scales the pattern, typed into the editor.
  let text = await page.inputValue("#source");
  text = text.replace("uniform float Kd = 1;", "uniform float Kd = 1;\n              uniform float scale = 2;\n              uniform float show_grid = 1;")
             .replace("float scoord = s;    float tcoord = t;", "float scoord = s * scale;    float tcoord = t * scale;");
  await page.fill("#source", text);
  await page.waitForSelector('[data-param="scale"][data-control="slider"]', { timeout: 15000 });
  check(await page.locator('[data-param="show_grid"][data-control="checkbox"]').count() === 1, "show_grid (a switch's name) has a checkbox");
  n = await renders(page);
  const edited = await imageSrc(page);
  check(edited !== first, "editing the shader re-renders it");
  check(await pixelDifference(page, first, edited) > 1, "the edited shader's image differs in its pixels");

  // 3. Move the slider with the mouse; the image follows.
  const range = page.locator('[data-param="scale"] input[type=range]');
  const box = await range.boundingBox();
  await page.mouse.move(box.x + box.width * 0.25, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width * 0.45, box.y + box.height / 2, { steps: 8 });
  await page.mouse.up();
  const moved = +(await range.inputValue());
  check(moved > 3, `the slider moved (scale ${moved})`);
  await page.waitForFunction((s) => document.getElementById("image").getAttribute("src") !== s, edited, { timeout: 15000 });
  // Let the last value's render land (the page sends the latest value after the one in flight).
  await page.waitForFunction(() => !document.getElementById("status").classList.contains("busy"), null, { timeout: 15000 });
  await page.waitForTimeout(300);
  await page.waitForFunction(() => !document.getElementById("status").classList.contains("busy"), null, { timeout: 15000 });
  const slid = await imageSrc(page);
  check(slid !== edited && (await pixelDifference(page, edited, slid)) > 1, "moving the slider changes the image");
  check(await page.locator('.name.touched[data-param="scale"]').count() === 1, "the moved parameter is marked as set");
  const timing = await page.textContent("#timing");
  console.log(`     page says: ${timing}`);
  // The cost gutter beside the line numbers: each line that ran carries its share of the time in
  // the shader's lines, and the shares make 100% (each shown rounded; under 0.05% a dot). The
  // brick has no includes; the VM's entry and exit is in the timing line.
  const costs = await page.$$eval("#costs .cost", (ds) => ds.map((d) => ({ text: d.textContent, title: d.title })));
  check(costs.length > 5, `the cost gutter marks the lines that ran (${costs.length})`);
  check(/VM [\d.]+ ms, [\d.]+% of it entering and leaving/.test(timing), "the timing line gives the VM's time");
  const total = costs.reduce((s, c) => s + (parseFloat(c.text) || 0), 0);
  check(Math.abs(total - 100) < 0.5 + 0.05 * costs.length, `the gutter's shares add up to 100% (${total.toFixed(1)})`);
  check(costs.some((c) => /instructions × lanes/.test(c.title)), "a cost's tooltip gives its instructions × lanes");
  if (shots) {
    mkdirSync(shots, { recursive: true });
    await page.screenshot({ path: path.join(shots, "preview.png") });
  }

  // 4. Break the shader: a misspelt name on a known line; the error shows at that line.
  text = await page.inputValue("#source");
  const lines = text.split("\n");
  const at = lines.findIndex((l) => l.includes("Ct = mix(Cmortar, Cbrick, w*h);"));
  lines[at] = lines[at].replace("Cbrick, w*h", "Cbrik, w*h");
  const line = at + 1;
  n = await renders(page);
  await page.click("#source");
  await page.fill("#source", lines.join("\n"));
  await page.waitForFunction(() => document.body.dataset.ok === "0", null, { timeout: 15000 });
  const gutterClass = await page.locator("#gutter div").nth(line - 1).getAttribute("class");
  check(gutterClass === "error", `the gutter marks line ${line} as an error`);
  const band = page.locator(`.band.error[data-line="${line}"]`);
  check(await band.count() === 1, `the editor highlights line ${line}`);
  const message = (await band.textContent()) || "";
  check(message.includes("Cbrik"), `the message at line ${line} names the mistake: "${message}"`);
  const listed = (await page.textContent("#diagnostics")) || "";
  check(listed.includes(`:${line}:`) && listed.includes("error"), "the diagnostics list gives the line");
  check(await imageSrc(page) === slid, "the last good image stays");
  check(await page.isVisible("#stale"), "the page says the image is the last good one");
  if (shots) await page.screenshot({ path: path.join(shots, "preview-error.png") });

  // 5. Fix it again: the error goes away and the image comes back.
  await page.fill("#source", text);
  await page.waitForFunction(() => document.body.dataset.ok === "1", null, { timeout: 15000 });
  check(await page.locator(".band.error").count() === 0, "fixing the shader clears the marks");
  check(consoleErrors.length === 0, "no errors in the page's console" + (consoleErrors.length ? ": " + consoleErrors.join("; ") : ""));
} catch (e) {
  console.log(`FAIL ${e.stack || e}`);
  failures++;
} finally {
  if (browser) await browser.close();
  child.kill("SIGTERM");
}
console.log(failures ? `${failures} check(s) failed` : "all checks passed");
process.exit(failures ? 1 : 0);
