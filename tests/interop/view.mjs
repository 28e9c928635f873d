// Opens pages written by `gltf-resample view` in headless Chromium (Debian's, driven by
// playwright-core; software WebGL by SwiftShader) and reports what each page itself says.
//
//   node tests/interop/view.mjs JOBS.json
//
// JOBS.json: [{"page": PATH, "waits": [MS, ...], "screenshot": PNG_PATH | null,
//              "webgl": true | false, "click": true | false}]
// Each wait is a run of its own: the page is opened afresh, left to play that long, and
// its `view-state` element read. With "click", the last run then clicks the first channel
// row and a point of the first error plot and reads the state after each. Prints one
// JSON array, one object per job: {"runs": [STATE, ...], "clicks": {...}, "console":
// [errors], "requests": [URLs fetched from outside the page], "extra_headings": N,
// "screenshot": {"halves": [PIXELS_NOT_BACKGROUND_LEFT, _RIGHT]}}.
import { readFileSync } from "node:fs";
import { inflateSync } from "node:zlib";
import { chromium } from "playwright-core";

const CHROMIUM = process.env.CHROMIUM ?? "/usr/bin/chromium";
const FLAGS = [
  "--no-sandbox",
  "--disable-gpu",
  "--disable-quic",
  "--no-first-run",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
  "--enable-unsafe-swiftshader",
  "--use-angle=swiftshader",
];

/// Decodes an 8-bit, non-interlaced RGB or RGBA PNG (what Chromium's screenshots are).
function decodePng(bytes) {
  let at = 8;
  let width = 0, height = 0, channels = 0;
  const idat = [];
  while (at < bytes.length) {
    const len = bytes.readUInt32BE(at);
    const type = bytes.toString("latin1", at + 4, at + 8);
    const body = bytes.subarray(at + 8, at + 8 + len);
    if (type === "IHDR") {
      width = body.readUInt32BE(0);
      height = body.readUInt32BE(4);
      if (body[8] !== 8 || body[12] !== 0) throw new Error("not an 8-bit, non-interlaced PNG");
      channels = { 2: 3, 6: 4 }[body[9]];
      if (!channels) throw new Error("PNG colour type " + body[9]);
    } else if (type === "IDAT") idat.push(body);
    at += 12 + len;
  }
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const out = Buffer.alloc(height * stride);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; x++) {
      const a = x >= channels ? out[y * stride + x - channels] : 0;
      const b = y > 0 ? out[(y - 1) * stride + x] : 0;
      const c = x >= channels && y > 0 ? out[(y - 1) * stride + x - channels] : 0;
      let v = line[x];
      if (filter === 1) v += a;
      else if (filter === 2) v += b;
      else if (filter === 3) v += (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c;
        const pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
        v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      out[y * stride + x] = v & 255;
    }
  }
  return { width, height, channels, pixels: out };
}

/// How many pixels in `box` differ from the most common colour there: 0 for a blank
/// region.
function nonBlank(png, box) {
  const counts = new Map();
  const colours = [];
  for (let y = Math.floor(box.y); y < Math.floor(box.y + box.height); y++) {
    for (let x = Math.floor(box.x); x < Math.floor(box.x + box.width); x++) {
      const i = (y * png.width + x) * png.channels;
      const key = (png.pixels[i] << 16) | (png.pixels[i + 1] << 8) | png.pixels[i + 2];
      colours.push(key);
      counts.set(key, (counts.get(key) ?? 0) + 1);
    }
  }
  const most = Math.max(...counts.values());
  return colours.length - most;
}

async function state(page) {
  return JSON.parse(await page.textContent("#view-state"));
}

async function runJob(browser, job) {
  const result = { runs: [], clicks: null, console: [], requests: [], screenshot: null };
  for (const [n, wait] of job.waits.entries()) {
    const last = n === job.waits.length - 1;
    const page = await browser.newPage({ viewport: { width: 1200, height: 800 } });
    page.on("console", (m) => { if (m.type() === "error") result.console.push(m.text()); });
    page.on("pageerror", (e) => result.console.push("pageerror: " + e.message));
    // Anything fetched but the page itself and what it holds (data: and blob: URLs).
    page.on("request", (r) => {
      const url = r.url();
      if (!/^(data|blob):/.test(url) && url !== "file://" + job.page) result.requests.push(url);
    });
    await page.goto("file://" + job.page);
    await page.waitForFunction(() => {
      const s = JSON.parse(document.getElementById("view-state").textContent);
      return s.errors.length > 0 || (s.loaded.length > 0 && s.loaded.every((x) => x) && s.played > 0);
    }, null, { timeout: 60000 });
    await page.waitForTimeout(wait);
    result.runs.push(await state(page));
    // Headings of the section a command adds under the tables (compare's ranking).
    result.extra_headings = await page.locator("#extra h2").count();
    if (last && job.screenshot) {
      const shot = await page.screenshot({ path: job.screenshot });
      const box = await page.locator("#stage").boundingBox();
      const png = decodePng(shot);
      // Below the file labels, which are drawn over the canvas.
      const half = { x: box.x, y: box.y + 40, width: box.width / 2, height: box.height - 40 };
      result.screenshot = {
        width: png.width,
        halves: [nonBlank(png, half), nonBlank(png, { ...half, x: box.x + box.width / 2 })],
      };
    }
    if (last && job.click) {
      const clicks = {};
      const row = page.locator("#channels tbody tr").first();
      if (await row.count()) {
        clicks.row = { node: Number(await row.getAttribute("data-node")), path: await row.getAttribute("data-path") };
        await row.click();
        clicks.after_row = await state(page);
      }
      const svg = page.locator("#plots svg").first();
      if (await svg.count()) {
        const box = await svg.boundingBox();
        await page.mouse.click(box.x + box.width * 0.25, box.y + box.height / 2);
        clicks.at_quarter = await state(page);
      }
      result.clicks = clicks;
    }
    await page.close();
  }
  return result;
}

const jobs = JSON.parse(readFileSync(process.argv[2], "utf8"));
const results = [];
for (const webgl of [true, false]) {
  const mine = jobs.filter((j) => (j.webgl ?? true) === webgl);
  if (mine.length === 0) continue;
  const flags = webgl ? FLAGS : [...FLAGS, "--disable-webgl", "--disable-3d-apis"];
  const browser = await chromium.launch({ executablePath: CHROMIUM, args: flags });
  for (const job of mine) results[jobs.indexOf(job)] = await runJob(browser, job);
  await browser.close();
}
console.log(JSON.stringify(results));
