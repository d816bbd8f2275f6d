// A small argument parser: --key value, --flag, --key value repeatable ('list': an array),
// positionals; unknown options are errors.
export function parseArgs(args, spec) {
  const out = { _: [] };
  for (let i = 0; i < args.length; i++) {
    const a = args[i];
    if (!a.startsWith('--')) {
      out._.push(a);
      continue;
    }
    const key = a.slice(2);
    if (!(key in spec)) throw new Error(`unknown option --${key}`);
    if (spec[key] === 'flag') {
      out[key] = true;
      continue;
    }
    if (i + 1 >= args.length) throw new Error(`--${key} needs a value`);
    if (spec[key] === 'list') (out[key] ??= []).push(args[++i]);
    else out[key] = args[++i];
  }
  return out;
}

export function numberOption(value, name, { min = -Infinity, max = Infinity, integer = false } = {}) {
  const v = Number(value);
  if (
    value === undefined ||
    value === '' ||
    !Number.isFinite(v) ||
    v < min ||
    v > max ||
    (integer && !Number.isInteger(v))
  ) {
    const range = `${Number.isFinite(min) ? ` from ${min}` : ''}${Number.isFinite(max) ? ` to ${max}` : ''}`;
    throw new Error(`--${name} must be ${integer ? 'a whole number' : 'a number'}${range} (got '${value}')`);
  }
  return v;
}
