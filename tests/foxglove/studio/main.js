// Starts Foxglove Studio 1.48's App (from @foxglove/studio-base, loaded by index.html) the way
// its web build does: the local file, WebSocket and remote file data sources, a deep link (the
// page's own URL: `?ds=foxglove-websocket&ds.url=ws://…` connects at once,
// `?ds=remote-file&ds.url=http://…/x.mcap` opens a file), settings in localStorage and
// layouts in memory. The layout store starts with the project's layout,
// bags/foxglove_layout.json (served as /layout.json), selected as the current layout, as if a
// person had imported it ("Import from file…") and picked it.
"use strict";

const LAYOUT_ID = "snn-foxglove-layout";

/** IAppConfiguration: app settings kept in localStorage. */
class Settings {
  constructor() {
    this.listeners = new Map();
  }
  get(key) {
    const v = localStorage.getItem(`studio.setting.${key}`);
    return v == undefined ? undefined : JSON.parse(v);
  }
  async set(key, value) {
    if (value === undefined) localStorage.removeItem(`studio.setting.${key}`);
    else localStorage.setItem(`studio.setting.${key}`, JSON.stringify(value));
    for (const cb of this.listeners.get(key) ?? []) cb(value);
  }
  addChangeListener(key, cb) {
    if (!this.listeners.has(key)) this.listeners.set(key, new Set());
    this.listeners.get(key).add(cb);
  }
  removeChangeListener(key, cb) {
    this.listeners.get(key)?.delete(cb);
  }
}

/** ILayoutStorage in memory, by namespace. */
class Layouts {
  constructor(initial) {
    this.byNamespace = new Map([["local", new Map(initial.map((l) => [l.id, l]))]]);
  }
  space(namespace) {
    if (!this.byNamespace.has(namespace)) this.byNamespace.set(namespace, new Map());
    return this.byNamespace.get(namespace);
  }
  async list(namespace) {
    return [...this.space(namespace).values()];
  }
  async get(namespace, id) {
    return this.space(namespace).get(id);
  }
  async put(namespace, layout) {
    this.space(namespace).set(layout.id, layout);
    return layout;
  }
  async delete(namespace, id) {
    this.space(namespace).delete(id);
  }
  async importLayouts({ fromNamespace, toNamespace }) {
    for (const l of await this.list(fromNamespace)) await this.put(toNamespace, l);
  }
}

async function main() {
  const data = await (await fetch("/layout.json")).json();
  const layout = {
    id: LAYOUT_ID,
    name: "snn arena",
    permission: "CREATOR_WRITE",
    baseline: { data, savedAt: new Date().toISOString() },
    working: undefined,
    syncInfo: undefined,
  };
  localStorage.setItem("studio.profile-data", JSON.stringify({ currentLayoutId: LAYOUT_ID }));
  await initI18n();
  const props = {
    deepLinks: [window.location.href],
    dataSources: [
      new McapLocalDataSourceFactory(),
      new Ros2LocalBagDataSourceFactory(),
      new FoxgloveWebSocketDataSourceFactory(),
      new RemoteDataSourceFactory(),
    ],
    appConfiguration: new Settings(),
    layoutStorage: new Layouts([layout]),
    extensionLoaders: [],
    enableGlobalCss: true,
  };
  ReactDOM.render(React.createElement(App, props), document.getElementById("root"));
  console.debug("App rendered");
}

main().catch((e) => console.error(`studio main: ${e.stack ?? e}`));
