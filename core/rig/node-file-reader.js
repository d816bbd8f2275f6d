// Node only: the FileReader that three's GLTFExporter uses to turn its Blobs into bytes (Node
// 20 has Blob but no FileReader). Import it before exporting GLB outside a browser; it does
// nothing where a FileReader exists. readAsArrayBuffer and readAsDataURL, onloadend/onload.
if (typeof globalThis.FileReader === 'undefined') {
  globalThis.FileReader = class FileReader {
    constructor() {
      this.result = null;
      this.onload = null;
      this.onloadend = null;
      this.onerror = null;
    }
    readAsArrayBuffer(blob) {
      this.#read(blob.arrayBuffer());
    }
    readAsDataURL(blob) {
      const type = blob.type || 'application/octet-stream';
      this.#read(blob.arrayBuffer().then((b) => `data:${type};base64,${Buffer.from(b).toString('base64')}`));
    }
    #read(promise) {
      promise.then(
        (r) => {
          this.result = r;
          this.onload?.({ target: this });
          this.onloadend?.({ target: this });
        },
        (e) => {
          this.onerror?.(e);
          this.onloadend?.({ target: this });
        },
      );
    }
  };
}
