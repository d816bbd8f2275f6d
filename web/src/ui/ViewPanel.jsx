// "View": which layers the viewer draws, following the pair, the target characters' layers,
// and resetting the camera.
import { memo } from 'react';
import { Toggle } from './Toggle.jsx';
import { TargetToggles } from './TargetToggles.jsx';

function ViewPanelView({ layers, setLayer, follow, setFollow, disabled, ghostHint, meshHint, plantsHint, targets, solved,
  onResetCamera, children }) {
  return (
    <>
      {children}
      <div className="toggles">
        <Toggle label="Original motion (ghost)" checked={layers.ghost} onChange={setLayer('ghost')}
          disabled={disabled || !!ghostHint} hint={ghostHint} />
        <Toggle label="Interaction mesh" checked={layers.mesh} onChange={setLayer('mesh')} disabled={disabled} hint={meshHint} />
        <Toggle label="Planted feet" checked={layers.plants} onChange={setLayer('plants')} disabled={disabled} hint={plantsHint} />
        <Toggle label="Collision capsules" checked={layers.capsules} onChange={setLayer('capsules')} disabled={disabled} />
        <Toggle label="Centre of gravity and support" checked={layers.balance} onChange={setLayer('balance')} disabled={disabled} />
        <Toggle label="Follow the pair" checked={follow} onChange={setFollow} disabled={disabled} />
      </div>
      {targets && <TargetToggles layers={layers} setLayer={setLayer} solved={solved} />}
      <button type="button" className="small-button" onClick={onResetCamera} disabled={disabled}>Reset camera</button>
    </>
  );
}

/** Memoised: the page re-renders on every frame of playback, this only when its props change. */
export const ViewPanel = memo(ViewPanelView);
