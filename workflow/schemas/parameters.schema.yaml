$schema: "https://json-schema.org/draft/2020-12/schema"
title: stochbuck parameter catalogue (config/parameters.yaml)
type: object
additionalProperties: false
required: [parameters]
properties:
  parameters:
    type: object
    minProperties: 1
    propertyNames:
      # snake_case names; the unit goes into the name (delta_v_kmh)
      pattern: "^[a-z][a-z0-9_]*$"
    additionalProperties:
      $ref: "#/$defs/parameter"
$defs:
  number:
    type: number
  truncation:
    type: object
    additionalProperties: false
    minProperties: 1
    properties:
      lower: {type: number}
      upper: {type: number}
  common:
    unit: {type: string}
    reference: {type: string}
    description: {type: string}
    source: {enum: [published, fitted]}
  parameter:
    type: object
    required: [family, unit]
    properties:
      family:
        enum: [normal, lognormal, uniform, conditional_normal, hurdle_exponential]
    allOf:
      - if: {properties: {family: {const: normal}}}
        then:
          required: [mu, sigma]
          additionalProperties: false
          properties:
            family: true
            unit: {type: string}
            reference: {type: string}
            description: {type: string}
            source: {enum: [published, fitted]}
            mu: {type: number}
            sigma: {type: number, exclusiveMinimum: 0}
            truncation: {$ref: "#/$defs/truncation"}
      - if: {properties: {family: {const: lognormal}}}
        then:
          required: [meanlog, sdlog]
          additionalProperties: false
          properties:
            family: true
            unit: {type: string}
            reference: {type: string}
            description: {type: string}
            source: {enum: [published, fitted]}
            meanlog: {type: number}
            sdlog: {type: number, exclusiveMinimum: 0}
            truncation: {$ref: "#/$defs/truncation"}
      - if: {properties: {family: {const: uniform}}}
        then:
          required: [min, max]
          additionalProperties: false
          properties:
            family: true
            unit: {type: string}
            reference: {type: string}
            description: {type: string}
            source: {enum: [published, fitted]}
            min: {type: number}
            max: {type: number}
      - if: {properties: {family: {const: conditional_normal}}}
        then:
          required: [covariate, intercept, slope, sigma]
          additionalProperties: false
          properties:
            family: true
            unit: {type: string}
            reference: {type: string}
            description: {type: string}
            source: {enum: [published, fitted]}
            covariate: {type: string}
            intercept: {type: number}
            slope: {type: number}
            sigma: {type: number, exclusiveMinimum: 0}
            truncation: {$ref: "#/$defs/truncation"}
      - if: {properties: {family: {const: hurdle_exponential}}}
        then:
          required: [covariate, logit_intercept, logit_slope, rate_per_mm]
          additionalProperties: false
          properties:
            family: true
            unit: {type: string}
            reference: {type: string}
            description: {type: string}
            source: {enum: [published, fitted]}
            covariate: {type: string}
            logit_intercept: {type: number}
            logit_slope: {type: number}
            rate_per_mm: {type: number, exclusiveMinimum: 0}
