// The joint mapping of one performer onto its target character: a row per target joint with
// a dropdown of the capture's joints ("unmapped" first), a search box over both names, and the
// chain colour of each mapped joint (the same colour marks the chain on both skeletons).
// A row under the pointer (or with focus) highlights its chain alone on both skeletons (onHover).
// Rows expose data-joint / data-source / data-edited for tests and tools.
import { useId, useMemo, useState } from 'react';
import { CHAIN_COLORS, chainOf, mappingRows } from '../model/targets.js';

export function MappingTable({ name, target, sourceJoints, onEdit, onReset, onHover = () => {} }) {
  const [query, setQuery] = useState('');
  const searchId = useId();
  const rows = useMemo(() => mappingRows(target, query), [target, query]);
  const edited = useMemo(() => mappingRows(target).filter((r) => r.edited).length, [target]);
  return (
    <div className="mapping" data-testid={`mapping-${name}`} data-valid={target.targetToSource ? 'true' : 'false'}>
      <div className="mapping-tools">
        <label htmlFor={searchId} className="visually-hidden">{`${name} mapping search`}</label>
        <input
          id={searchId}
          type="search"
          placeholder="Search joints"
          value={query}
          onChange={(e) => setQuery(e.target.value)}
        />
        <button
          type="button"
          className="small-button"
          onClick={onReset}
          disabled={!edited}
          title="Back to the automatic mapping"
        >
          Reset
        </button>
      </div>
      {target.mappingError && (
        <p className="mapping-error" role="status">
          Not used until fixed: {target.mappingError}
        </p>
      )}
      <table className="mapping-table">
        <thead>
          <tr>
            <th scope="col">Target joint</th>
            <th scope="col">Follows</th>
          </tr>
        </thead>
        <tbody>
          {rows.map((r) => {
            const chain = r.source ? (chainOf(r.slot) ?? 'trunk') : null;
            return (
              <tr
                key={r.joint}
                data-joint={r.joint}
                data-source={r.source ?? ''}
                data-edited={r.edited ? 'true' : 'false'}
                className={r.edited ? 'edited' : ''}
                title={r.reason}
                onPointerEnter={() => onHover(r.joint)}
                onPointerLeave={() => onHover(null)}
                onFocus={() => onHover(r.joint)}
                onBlur={() => onHover(null)}
              >
                <th scope="row">
                  <i
                    className="chain-dot"
                    aria-hidden="true"
                    style={{ background: chain ? CHAIN_COLORS[chain] : 'transparent' }}
                  />
                  {/* a namespace (mixamorig:) would hide the name in a narrow column; the title has it all */}
                  <span title={r.joint}>{r.joint.replace(/^.*[:|]/, '')}</span>
                </th>
                <td>
                  <select
                    aria-label={`${name} ${r.joint} source`}
                    value={r.source ?? ''}
                    onChange={(e) => onEdit(r.joint, e.target.value || null)}
                  >
                    <option value="">unmapped</option>
                    {sourceJoints.map((j) => (
                      <option key={j} value={j}>
                        {j}
                      </option>
                    ))}
                  </select>
                </td>
              </tr>
            );
          })}
        </tbody>
      </table>
      {!rows.length && <p className="dim">No joint matches “{query}”.</p>}
    </div>
  );
}
