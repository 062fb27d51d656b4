// The browser tests' check list (node alone: no npm packages, so shaders.mjs can use it).
// Collects failed checks; finish() prints them and exits non-zero when there are any.
export class Checks {
  constructor() {
    this.failed = [];
    this.count = 0;
  }
  expect(ok, message) {
    ++this.count;
    if (!ok) {
      this.failed.push(message);
      console.log(`FAIL: ${message}`);
    }
    return ok;
  }
  finish() {
    console.log(`${this.count - this.failed.length} of ${this.count} checks passed`);
    process.exit(this.failed.length ? 1 : 0);
  }
}
