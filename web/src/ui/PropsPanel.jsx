// The scene's props in the characters panel: "Add prop" (a .glb/.gltf with a mesh, or a one-root
// .bvh), and per prop its kind (moving: solved as a rigid body; fixed: never moves), the character
// a moving prop grows with, and Remove.
import { useRef } from 'react';

export function PropsPanel({ props, names, disabled, onAdd, onUpdate, onRemove }) {
  const input = useRef(null);
  return (
    <div className="props-panel" data-testid="props-panel">
      <ul className="character-list">
        {props.map((p, i) => (
          <li key={`${p.name}-${i}`} className="character-card" data-testid="prop-card">
            <div className="character-head">
              <i
                className="swatch"
                style={{ background: p.kind === 'fixed' ? '#8a94a6' : '#c98a3d' }}
                aria-hidden="true"
              />
              <span className="character-name">{p.name}</span>
              <span className="dim">{p.frameCount > 1 ? `${p.frameCount} frames` : 'placed'}</span>
            </div>
            <label className="field">
              <span>Kind</span>
              <select
                aria-label={`${p.name} kind`}
                value={p.kind}
                disabled={disabled}
                onChange={(e) => onUpdate(i, { kind: e.target.value })}
              >
                <option value="moving">moving (solved, rigid)</option>
                <option value="fixed">fixed (environment)</option>
              </select>
            </label>
            {p.kind === 'moving' && (
              <label className="field">
                <span>Scales with</span>
                <select
                  aria-label={`${p.name} scales with`}
                  value={p.scaleWith ?? ''}
                  disabled={disabled}
                  onChange={(e) => onUpdate(i, { scaleWith: e.target.value === '' ? null : Number(e.target.value) })}
                >
                  <option value="">its own size</option>
                  {names.map((n, c) => (
                    <option key={c} value={c}>
                      {n}
                    </option>
                  ))}
                </select>
              </label>
            )}
            <button type="button" className="small-button" onClick={() => onRemove(i)} disabled={disabled}>
              Remove
            </button>
          </li>
        ))}
      </ul>
      <input
        ref={input}
        type="file"
        accept=".glb,.gltf,.fbx,.bvh"
        hidden
        data-testid="prop-file"
        onChange={(e) => {
          const f = e.target.files?.[0];
          e.target.value = '';
          if (f) onAdd(f);
        }}
      />
      <button type="button" className="small-button" disabled={disabled} onClick={() => input.current?.click()}>
        Add prop
      </button>
    </div>
  );
}
