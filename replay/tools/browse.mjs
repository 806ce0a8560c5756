// Drives headless Chromium (Debian's /usr/bin/chromium, software WebGL through SwiftShader)
// over replay pages with playwright-core, as a job file says, and writes what it saw:
//
//   node tools/browse.mjs JOB.json RESULT.json
//
// JOB: {"pages": [{"url": "file:///...", "viewport": [w, h], "steps": [STEP, ...]}, ...]}
// STEP: {"seek": t} -> the frame time shown | {"state": true} -> window.replay.state()
//     | {"box": true} -> the vehicle's screen box | {"vehicle": false|true} (hide/show it)
//     | {"viewport": [w, h]} (resize the page) | {"overlays": false|true} (hide/show readout and legend)
//     | {"shot": "/path.png"} (a screenshot of the 3D view) | {"pageShot": "/path.png"} (of the whole page)
//     | {"duration": true} | {"eval": "js"}
// RESULT: per page {url, console: [{type, text}], pageErrors, requests (every URL requested),
//   results: [per step]; for a replay page also loadMilliseconds (goto to window.replay set)
//   and timing (the page's own marks, ms since navigation start): measured, for the report}.
import { readFileSync, writeFileSync, mkdirSync } from "node:fs";
import { dirname } from "node:path";
import { chromium } from "playwright-core";

const [jobPath, resultPath] = process.argv.slice(2);
if (!jobPath || !resultPath) {
  console.error("usage: node tools/browse.mjs JOB.json RESULT.json");
  process.exit(2);
}
const job = JSON.parse(readFileSync(jobPath, "utf8"));
const executablePath = process.env.CHROMIUM || "/usr/bin/chromium";

const browser = await chromium.launch({
  executablePath,
  headless: true,
  args: [
    "--no-sandbox",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-domain-reliability",
    "--disable-sync",
    "--no-first-run",
    "--no-default-browser-check",
    "--metrics-recording-only",
    "--force-color-profile=srgb",
    "--font-render-hinting=none",
  ],
});

const results = [];
try {
  for (const spec of job.pages) {
    const [width, height] = spec.viewport || [960, 600];
    const context = await browser.newContext({ viewport: { width, height }, deviceScaleFactor: 1 });
    const page = await context.newPage();
    const seen = { url: spec.url, console: [], pageErrors: [], requests: [], failedRequests: [], results: [] };
    page.on("console", (m) => seen.console.push({ type: m.type(), text: m.text() }));
    page.on("pageerror", (e) => seen.pageErrors.push(String(e)));
    page.on("request", (r) => seen.requests.push(r.url()));
    page.on("requestfailed", (r) => seen.failedRequests.push(`${r.url()}: ${r.failure()?.errorText}`));
    const started = performance.now();
    await page.goto(spec.url, { waitUntil: "load" });
    // A replay page is ready when its script has drawn the first frame (window.replay set).
    const replayPage = await page.evaluate(() => document.getElementById("replay-data") !== null);
    if (replayPage) {
      await page.waitForFunction(() => window.replay !== undefined, null, { timeout: 120000 });
      seen.loadMilliseconds = performance.now() - started;
      // In the page's clock: navigation start to the first frame drawn, and its parts.
      seen.timing = await page.evaluate(() => window.replay.timing);
    }
    for (const step of spec.steps || []) {
      let value = null;
      if ("seek" in step) value = await page.evaluate((t) => window.replay.seek(t), step.seek);
      else if (step.state) value = await page.evaluate(() => window.replay.state());
      else if (step.box) value = await page.evaluate(() => window.replay.vehicleBox());
      else if (step.duration) value = await page.evaluate(() => window.replay.duration);
      else if (step.viewport) {
        await page.setViewportSize({ width: step.viewport[0], height: step.viewport[1] });
        value = await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => done(innerWidth))));
      } else if ("overlays" in step) await page.evaluate((on) => window.replay.setOverlays(on), step.overlays);
      else if ("vehicle" in step) await page.evaluate((on) => window.replay.setVehicleVisible(on), step.vehicle);
      else if (step.eval) value = await page.evaluate(step.eval);
      else if (step.shot) {
        mkdirSync(dirname(step.shot), { recursive: true });
        await page.locator("#view canvas").screenshot({ path: step.shot, animations: "disabled" });
        value = step.shot;
      } else if (step.pageShot) {
        mkdirSync(dirname(step.pageShot), { recursive: true });
        await page.screenshot({ path: step.pageShot, fullPage: true });
        value = step.pageShot;
      } else throw new Error(`unknown step ${JSON.stringify(step)}`);
      seen.results.push(value);
    }
    results.push(seen);
    await context.close();
  }
} finally {
  await browser.close();
}
writeFileSync(resultPath, JSON.stringify({ chromium: browser.version(), pages: results }, null, 1));
