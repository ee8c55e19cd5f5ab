$schema: "https://json-schema.org/draft/2020-12/schema"
description: primsel study configuration (config.yaml)
type: object
$defs:
  learner_name:
    type: string
    enum: [random, euclidean, direct_global, covariance_local, kissme_global, kissme_local, lmnn_global, lmnn_local]
  positive_int:
    type: integer
    minimum: 1
  dataset:
    type: object
    additionalProperties: false
    required: [alpha, noise_dims, n_train, n_test, edge_fraction]
    properties:
      alpha: {type: number, exclusiveMinimum: 0, description: "warp power of eq. (18)"}
      noise_dims: {type: integer, minimum: 0, description: "irrelevant U[0,1] dimensions"}
      n_train: {$ref: "#/$defs/positive_int"}
      n_test: {$ref: "#/$defs/positive_int"}
      edge_fraction: {type: number, exclusiveMinimum: 0, maximum: 1}
properties:
  near_far:
    type: object
    additionalProperties: false
    required: [eps]
    properties:
      eps: {type: number, minimum: 0, description: "tolerance of the near/far split"}
  learners:
    type: array
    minItems: 1
    uniqueItems: true
    items: {$ref: "#/$defs/learner_name"}
  learner_params:
    type: object
    propertyNames: {$ref: "#/$defs/learner_name"}
    additionalProperties: {type: object}
  synthetic:
    type: object
    additionalProperties: false
    required: [seeds, n_primitives, dim, datasets, tables]
    properties:
      seeds:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 0}
        description: replicate seeds, a list of non-negative integers
      n_primitives: {$ref: "#/$defs/positive_int"}
      dim: {$ref: "#/$defs/positive_int"}
      datasets:
        type: object
        minProperties: 1
        propertyNames: {pattern: "^[a-z][a-z0-9_]*$"}
        additionalProperties: {$ref: "#/$defs/dataset"}
      tables:
        type: object
        propertyNames: {pattern: "^[a-z][a-z0-9_]*$"}
        additionalProperties:
          type: array
          minItems: 1
          items: {type: string}
  figure1:
    type: object
    additionalProperties: false
    required: [seed, n_primitives, alpha, noise_dims, n_train, n_test, grid, noise_value, learners]
    properties:
      seed: {type: integer, minimum: 0}
      n_primitives: {type: integer, minimum: 2}
      alpha: {type: number, exclusiveMinimum: 0}
      noise_dims: {type: integer, minimum: 0}
      n_train: {$ref: "#/$defs/positive_int"}
      n_test: {$ref: "#/$defs/positive_int"}
      grid: {type: integer, minimum: 4}
      noise_value: {type: number}
      learners:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/learner_name"}
required: [near_far, learners, learner_params, synthetic, figure1]
