// One performer's target character, inside its card in the characters panel: "Scaled copy"
// (the default) or a character file (FBX, glTF/GLB with a skinned mesh, or a BVH whose first
// frame is the rest pose), dropped on the card or picked; then its joint mapping.
import { useId, useState } from 'react';
import { MappingTable } from './MappingTable.jsx';

export const TARGET_ACCEPT = '.glb,.gltf,.fbx,.bvh';

export function TargetPanel({ name, target, sourceJoints, onLoad, onClear, onEdit, onReset, onHover, disabled }) {
  const id = useId();
  const [over, setOver] = useState(false);
  const drop = (e) => {
    e.preventDefault();
    e.stopPropagation(); // a character file dropped here is not a clip for the page
    setOver(false);
    if (e.dataTransfer.files?.[0]) onLoad(e.dataTransfer.files[0]);
  };
  return (
    <div
      className={`target ${over ? 'drop-over' : ''}`}
      data-testid={`target-${name}`}
      data-target={target ? target.file : ''}
      onDrop={drop}
      onDragLeave={() => setOver(false)}
      onDragOver={(e) => {
        e.preventDefault();
        e.stopPropagation();
        setOver(true);
      }}
    >
      <div className="target-head">
        <span className="target-label">Target</span>
        <span className="target-file" title={target?.file}>
          {target ? target.rig.name : 'Scaled copy'}
        </span>
        {target && (
          <span className="dim">
            {target.rig.joints.length} joints{target.rig.mesh ? '' : ', no mesh'}
          </span>
        )}
      </div>
      <div className="target-actions">
        <label htmlFor={id} className={`small-button file-button ${disabled ? 'disabled' : ''}`}>
          Load character…
        </label>
        <input
          id={id}
          type="file"
          accept={TARGET_ACCEPT}
          className="visually-hidden"
          aria-label={`${name} target character`}
          disabled={disabled}
          onChange={(e) => {
            const f = e.target.files?.[0];
            e.target.value = '';
            if (f) onLoad(f);
          }}
        />
        {target && (
          <button type="button" className="small-button" onClick={onClear}>
            Use scaled copy
          </button>
        )}
      </div>
      {target && (
        <details className="mapping-details">
          <summary>Joint mapping{target.targetToSource ? '' : ' (not usable)'}</summary>
          <MappingTable
            name={name}
            target={target}
            sourceJoints={sourceJoints}
            onEdit={onEdit}
            onReset={onReset}
            onHover={onHover}
          />
        </details>
      )}
    </div>
  );
}
