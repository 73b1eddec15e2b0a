// Drives Foxglove Studio 1.48 (the page serve.mjs serves) in headless Chromium over the
// DevTools protocol (puppeteer-core with the system's chromium), as a person would look at it.
//
//   node tests/foxglove/studio/drive.mjs NODE_MODULES PAGE_URL MODE ARG OUT.png SECONDS
//
// MODE `live`: ARG is a Foxglove WebSocket URL; the page opens it through its deep link
// (`?ds=foxglove-websocket&ds.url=ARG`). MODE `file`: ARG is the http URL of an .mcap file
// (serve.mjs serves bags/), opened as a remote file (`?ds=remote-file&ds.url=ARG`; Studio's
// "Open local file" uses the File System Access picker, which the DevTools protocol cannot
// answer). Then it waits until the
// 3D panel of the layout has resolved its frames, takes a screenshot to OUT.png and prints one
// JSON line: the topics Studio lists, the problems it shows, the 3D panel's frames, and the
// console errors. Exits 1 (after printing what it has) if SECONDS pass first.
import { createRequire } from "node:module";

const [modules, page_url, mode, arg, out, seconds] = process.argv.slice(2);
const require = createRequire(import.meta.url);
const puppeteer = require(`${modules}/puppeteer-core`);

// Nothing reaches off the machine: no background networking, updates, metrics or sync (the
// namespace the tests run it in has only a loopback interface anyway).
const args = [
  "--no-sandbox",
  "--headless=new",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-default-apps",
  "--disable-domain-reliability",
  "--disable-sync",
  "--disable-breakpad",
  "--disable-client-side-phishing-detection",
  "--metrics-recording-only",
  "--no-pings",
  "--no-first-run",
  "--no-default-browser-check",
  "--disable-features=Translate,OptimizationHints,MediaRouter,AutofillServerCommunication",
  "--use-gl=angle",
  "--use-angle=swiftshader",
  "--enable-unsafe-swiftshader",
  "--window-size=1400,900",
];

const result = { mode, topics: [], problems: [], frames: [], errors: [], screenshot: out };
let browser;
let finished = false;
async function finish(code) {
  if (finished) return;
  finished = true;
  console.log(JSON.stringify(result));
  if (browser) await browser.close().catch(() => {});
  process.exit(code);
}
setTimeout(() => finish(1), Number(seconds) * 1000);
process.on("unhandledRejection", (e) => {
  result.errors.push(`driver: ${String(e).slice(0, 300)}`);
  finish(1);
});

async function main() {
  browser = await puppeteer.launch({
    executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
    args,
    defaultViewport: { width: 1400, height: 900 },
    headless: true,
  });
  const page = await browser.newPage();
  page.on("console", (m) => {
    if (m.type() === "error") result.errors.push(m.text().slice(0, 300));
  });
  page.on("pageerror", (e) => result.errors.push(`pageerror: ${String(e).slice(0, 300)}`));

  const url = new URL(page_url);
  if (mode === "live") {
    url.searchParams.set("ds", "foxglove-websocket");
    url.searchParams.set("ds.url", arg);
  }
  if (mode === "file") {
    // "Open connection" → "Remote file" with the URL, as its deep link does it
    url.searchParams.set("ds", "remote-file");
    url.searchParams.set("ds.url", arg);
  }
  const text = () => page.evaluate(() => document.body.innerText);
  const until = (what, f, ...a) =>
    page.waitForFunction(f, { timeout: Number(seconds) * 1000, polling: 250 }, ...a).catch((e) => {
      result.errors.push(`waiting for ${what}: ${e.message.slice(0, 200)}`);
      return finish(1);
    });
  /** Clicks the first element whose own text is `label` (a button, a tab, a list item). */
  const clickText = (label) =>
    page.evaluate((label) => {
      const all = [...document.querySelectorAll("button, [role=button], [role=tab], li, div, span")];
      // the innermost such element: its click bubbles up to whichever handler is listening
      const hit = all.filter((e) => e.innerText?.trim() === label).pop();
      if (!hit) return false;
      hit.click();
      return true;
    }, label);

  page.setDefaultTimeout(Number(seconds) * 1000);
  page.setDefaultNavigationTimeout(Number(seconds) * 1000);
  await page.goto(url.toString(), { waitUntil: "domcontentloaded" });
  await until("the app", () => document.body.innerText.includes("Data source"));
  // the topics listed in the data source sidebar, with their types and message counts
  await until("the topics", () =>
    ["/tf", "/tf_static", "/arena_markers", "/path"].every((t) =>
      document.body.innerText.split("\n").includes(t),
    ),
  );
  // what the 3D panel needs has arrived (live: wait for a few seconds of the trial)
  await until("tf messages", () => {
    const lines = document.body.innerText.split("\n");
    const at = lines.indexOf("/tf");
    return at >= 0 && Number((lines[at + 2] ?? "").replace(/,/g, "")) > 0;
  });
  await new Promise((r) => setTimeout(r, mode === "live" ? 8000 : 3000));
  // the 3D panel's first-run hint ("Open settings to configure topics and layers")
await page.evaluate(() => document.querySelector('button[aria-label="Dismiss"]')?.click());
  const lines = (await text()).split("\n");
  for (let i = 0; i + 1 < lines.length; i++) {
    if (lines[i].startsWith("/") && lines[i + 1].includes("/msg/")) {
      result.topics.push({ topic: lines[i], type: lines[i + 1], count: lines[i + 2] });
    }
  }
  result.source = lines.slice(lines.indexOf("CURRENT SOURCE") + 1, lines.indexOf("CURRENT SOURCE") + 3);
  await page.screenshot({ path: out });

  // the Problems tab of the data source sidebar
  await clickText("Problems");
  await new Promise((r) => setTimeout(r, 1000));
  result.problems_tab = await page.evaluate(() => {
    const panel = [...document.querySelectorAll("[role=tabpanel]")].find((p) => !p.hidden);
    return panel ? panel.innerText : document.body.innerText.slice(0, 1500);
  });
  await clickText("Topics");

  // the 3D panel's settings: its frames and any error it flags (MUI's error icons)
  await page.evaluate(() => {
    document.querySelector('[data-testid="SettingsIcon"]')?.closest("button")?.click();
  });
  await until("the 3D panel's settings", () => document.body.innerText.includes("Transforms"));
  await new Promise((r) => setTimeout(r, 1000));
  result.settings = await page.evaluate(() => document.body.innerText.slice(0, 4000));
  const settings = () =>
    page.evaluate(() => {
      const boxes = [...document.querySelectorAll("div")].filter(
        (d) => d.innerText?.startsWith("3D panel settings") && d.innerText.includes("Transforms"),
      );
      const box = boxes.pop();
      if (!box) return null;
      const icons = box.querySelectorAll('[data-testid="ErrorIcon"], [data-testid="ErrorOutlineIcon"]');
      return { text: box.innerText, error_icons: icons.length };
    });
  const folded = (await settings())?.text.split("\n").find((l) => /^Transforms \(\d+\)$/.test(l));
  if (folded) await clickText(folded);
  await new Promise((r) => setTimeout(r, 1500));
  const open = await settings();
  result.settings = open?.text ?? "";
  result.error_icons = open?.error_icons ?? -1;
  // the frames listed under Transforms (up to the next section, Topics)
  const rows = result.settings.split("\n");
  const from = rows.findIndex((l) => l.startsWith("Transforms"));
  const to = rows.indexOf("Topics");
  if (from >= 0 && to > from) result.frames = rows.slice(from + 1, to);
  await finish(0);
}

main().catch((e) => {
  result.errors.push(`driver: ${String(e).slice(0, 300)}`);
  finish(1);
});
