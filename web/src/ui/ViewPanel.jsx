// "View": which layers the viewer draws, following the pair, the target characters' layers,
// and resetting the camera.
import { memo } from 'react';
import { Toggle } from './Toggle.jsx';
import { TargetToggles } from './TargetToggles.jsx';

function ViewPanelView({
  layers,
  setLayer,
  follow,
  setFollow,
  disabled,
  ghostHint,
  meshHint,
  plantsHint,
  targets,
  solved,
  onResetCamera,
  children,
}) {
  const toggle = (key, label, hint = null) => (
    <Toggle label={label} checked={layers[key]} onChange={setLayer(key)} disabled={disabled} hint={hint} />
  );
  return (
    <>
      {children}
      <div className="toggles">
        <Toggle
          label="Original motion (ghost)"
          checked={layers.ghost}
          onChange={setLayer('ghost')}
          disabled={disabled || !!ghostHint}
          hint={ghostHint}
        />
        {toggle('mesh', 'Interaction mesh', meshHint)}
        {toggle('plants', 'Planted feet', plantsHint)}
        {toggle('capsules', 'Collision capsules')}
        {toggle('balance', 'Centre of gravity and support')}
        <Toggle label="Follow the pair" checked={follow} onChange={setFollow} disabled={disabled} />
      </div>
      {targets && <TargetToggles layers={layers} setLayer={setLayer} solved={solved} />}
      <button type="button" className="small-button" onClick={onResetCamera} disabled={disabled}>
        Reset camera
      </button>
    </>
  );
}

/** Memoised: the page re-renders on every frame of playback, this only when its props change. */
export const ViewPanel = memo(ViewPanelView);
